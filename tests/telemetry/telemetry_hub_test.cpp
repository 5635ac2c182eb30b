#include "vantage/telemetry/telemetry_hub.hpp"

#include <dds/dds.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <set>
#include <string>
#include <thread>

#include "test_support.hpp"
#include "vantage/runtime/cpu_affinity.hpp"
#include "vantage/telemetry/telemetry_subscriber.hpp"

// Allocation counter: counts operator new calls made on a thread while its t_counting is set.
namespace {
std::atomic<std::uint64_t> g_allocations{0};
thread_local bool t_counting = false;
void* counted_alloc(std::size_t n) {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* counted_aligned_alloc(std::size_t n, std::align_val_t al) {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(al);
  void* p = std::aligned_alloc(a, (n + a - 1) / a * a);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_aligned_alloc(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_aligned_alloc(n, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace vantage::telemetry {
namespace {

using namespace testing;
using Clock = std::chrono::steady_clock;

TelemetryConfig fast_config(int domain) {
  TelemetryConfig c;
  c.domain_id = domain;
  c.camera_pose_rate_hz = 1000;
  c.map_stats_rate_hz = 1000;
  c.view_selection_rate_hz = 1000;
  c.timing_rate_hz = 1000;
  c.object_stats_rate_hz = 1000;
  return c;
}

// Whether a received sample carries this process's nonce (see test_support.hpp).
bool is_ours(const AnySample& sample) {
  auto tagged = [](std::uint64_t v) { return v >= nonce() && v < nonce() + 1000000; };
  switch (topic_of(sample)) {
    case Topic::kCameraPose:
      return tagged(std::get<CameraPoseSample>(sample).iteration);
    case Topic::kMapStats:
      return tagged(std::get<MapStatsSample>(sample).iteration);
    case Topic::kViewSelectionStats:
      return tagged(std::get<ViewSelectionStatsSample>(sample).updates);
    case Topic::kComponentTiming:
      return tagged(std::get<ComponentTimingSample>(sample).steps);
    case Topic::kObjectStats:
      return tagged(std::get<ObjectStatsSample>(sample).frames);
    case Topic::kRunSummary:
      return std::get<RunSummarySample>(sample).iterations == nonce();
  }
  return false;
}

// Calls publish() and collects our samples every 10 ms until done(got) or timeout_s.
template <class Publish, class Done>
bool pump(TelemetrySubscriber& sub, std::vector<AnySample>& got, Publish&& publish, Done&& done,
          double timeout_s) {
  const auto start = Clock::now();
  std::vector<AnySample> batch;
  while (seconds_since(start) < timeout_s) {
    publish();
    batch.clear();
    sub.wait(batch, 0.01);
    for (AnySample& s : batch) {
      if (is_ours(s)) got.push_back(std::move(s));
    }
    if (done(got)) return true;
  }
  return false;
}

std::size_t count_topic(const std::vector<AnySample>& got, Topic t) {
  std::size_t n = 0;
  for (const AnySample& s : got) n += topic_of(s) == t;
  return n;
}

TEST(TelemetryHub, EveryTopicRoundTripsExactlyInOneProcess) {
  use_loopback_profile();
  TelemetryHub hub(fast_config(test_domain()));
  TelemetrySubscriber sub(test_domain());
  Reporter reporter = hub.make_reporter("test");
  EXPECT_TRUE(reporter.connected());
  EXPECT_TRUE(hub.publish_run_summary(run_summary(), 5.0));

  std::vector<AnySample> got;
  auto has_all = [](const std::vector<AnySample>& g) {
    bool mapping = false, view = false;
    for (const AnySample& s : g) {
      if (const auto* t = std::get_if<ComponentTimingSample>(&s)) {
        mapping = mapping || t->component.view() == "mapping";
        view = view || t->component.view() == "view_selection";
      }
    }
    return mapping && view && count_topic(g, Topic::kCameraPose) > 0 &&
           count_topic(g, Topic::kMapStats) > 0 && count_topic(g, Topic::kViewSelectionStats) > 0 &&
           count_topic(g, Topic::kObjectStats) > 0 && count_topic(g, Topic::kRunSummary) > 0;
  };
  const bool complete = pump(
      sub, got,
      [&] {
        reporter.report(camera_pose());
        reporter.report(map_stats());
        reporter.report(view_selection());
        reporter.report(component_timing("mapping"));
        reporter.report(component_timing("view_selection"));
        reporter.report(object_stats());
      },
      has_all, 20.0);
  ASSERT_TRUE(complete) << "got " << got.size() << " samples";

  for (const AnySample& s : got) {
    switch (topic_of(s)) {
      case Topic::kCameraPose:
        EXPECT_EQ(std::get<CameraPoseSample>(s), camera_pose());
        break;
      case Topic::kMapStats:
        EXPECT_EQ(std::get<MapStatsSample>(s), map_stats());
        break;
      case Topic::kViewSelectionStats:
        EXPECT_EQ(std::get<ViewSelectionStatsSample>(s), view_selection());
        break;
      case Topic::kComponentTiming: {
        const auto& t = std::get<ComponentTimingSample>(s);
        EXPECT_EQ(t,
                  component_timing(t.component.view() == "mapping" ? "mapping" : "view_selection"));
        break;
      }
      case Topic::kObjectStats:
        EXPECT_EQ(std::get<ObjectStatsSample>(s), object_stats());
        break;
      case Topic::kRunSummary:
        EXPECT_EQ(std::get<RunSummarySample>(s), run_summary());
        break;
    }
  }
  const HubStats stats = hub.stats();
  EXPECT_EQ(stats.write_errors, 0u);
  EXPECT_EQ(stats.run_summaries, 1u);
  for (std::size_t i = 0; i < kRingTopicCount; ++i) EXPECT_GT(stats.written[i], 0u) << i;
}

TEST(TelemetryHub, RunSummaryReachesALateJoiningSubscriber) {
  use_loopback_profile();
  TelemetryHub hub(fast_config(test_domain()));
  // Nobody is subscribed yet: nothing to wait for, so this returns at once.
  EXPECT_TRUE(hub.publish_run_summary(run_summary(), 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));

  TelemetrySubscriber sub(test_domain(), {Topic::kRunSummary});
  std::vector<AnySample> got;
  ASSERT_TRUE(pump(
      sub, got, [] {}, [](const auto& g) { return !g.empty(); }, 20.0));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(std::get<RunSummarySample>(got[0]), run_summary());
}

TEST(TelemetryHub, RateLimitKeepsTheNewestSample) {
  use_loopback_profile();
  TelemetryConfig config = fast_config(test_domain());
  config.camera_pose_rate_hz = 20;
  TelemetryHub hub(config);
  TelemetrySubscriber sub(test_domain(), {Topic::kCameraPose});
  Reporter reporter = hub.make_reporter("camera");

  // Establish the path first (best-effort samples before discovery are lost).
  std::vector<AnySample> got;
  ASSERT_TRUE(pump(
      sub, got, [&] { reporter.report(camera_pose(0)); }, [](const auto& g) { return !g.empty(); },
      20.0));
  ASSERT_TRUE(hub.flush(5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const HubStats before = hub.stats();

  const auto start = Clock::now();
  constexpr std::uint64_t kReports = 200;
  for (std::uint64_t k = 1; k <= kReports; ++k) {
    EXPECT_TRUE(reporter.report(camera_pose(k)));
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  const double elapsed_s = seconds_since(start);
  ASSERT_TRUE(hub.flush(5.0));
  const HubStats after = hub.stats();
  const std::uint64_t written = after.written[0] - before.written[0];
  EXPECT_GE(written, 1u);
  EXPECT_LE(static_cast<double>(written), elapsed_s * config.camera_pose_rate_hz + 2.0)
      << "elapsed " << elapsed_s << " s";
  // Every accepted sample was either written or superseded by a newer one.
  EXPECT_EQ(written + (after.superseded - before.superseded), kReports);

  got.clear();
  ASSERT_TRUE(pump(
      sub, got, [] {},
      [](const auto& g) {
        return !g.empty() && std::get<CameraPoseSample>(g.back()) == camera_pose(kReports);
      },
      10.0))
      << "the newest sample was not delivered";
}

TEST(TelemetryHub, DisabledHubMakesNoDdsCall) {
  // A profile that cannot start DDS: if the hub touched DDS, it would throw.
  ::setenv("CYCLONEDDS_URI", "file:///nonexistent/vantage-no-such-profile.xml", 1);
  const std::uint64_t participants = TelemetryHub::participants_created();
  TelemetryConfig config;
  config.enabled = false;
  config.domain_id = test_domain(true);
  {
    TelemetryHub hub(config);
    EXPECT_FALSE(hub.enabled());
    Reporter reporter = hub.make_reporter("anything");
    EXPECT_FALSE(reporter.connected());
    EXPECT_TRUE(reporter.report(camera_pose()));
    EXPECT_TRUE(reporter.report(component_timing("x")));
    EXPECT_TRUE(hub.flush());
    EXPECT_TRUE(hub.publish_run_summary(run_summary()));
    EXPECT_EQ(hub.stats().run_summaries, 0u);
  }
  EXPECT_EQ(TelemetryHub::participants_created(), participants);
  dds_entity_t found[4];
  EXPECT_EQ(dds_lookup_participant(static_cast<dds_domainid_t>(test_domain(true)), found, 4), 0);
  use_loopback_profile();
}

void expect_start_error(const std::string& uri, int domain) {
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  TelemetryConfig config;
  config.domain_id = domain;
  const std::string prefix =
      "telemetry: cannot start DDS (domain " + std::to_string(domain) + "): ";
  for (int which = 0; which < 2; ++which) {
    try {
      if (which == 0) {
        TelemetryHub hub(config);
      } else {
        TelemetrySubscriber sub(domain);
      }
      ADD_FAILURE() << "no error with CYCLONEDDS_URI=" << uri;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
      EXPECT_GT(what.size(), prefix.size()) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_NE(what.find(uri), std::string::npos) << what;
    }
  }
  use_loopback_profile();
}

TEST(TelemetryHub, BadProfileIsAOneLineErrorAtConstruction) {
  expect_start_error("file:///nonexistent/vantage-no-such-profile.xml", test_domain(true));

  const std::filesystem::path bad = std::filesystem::temp_directory_path() /
                                    ("vantage_bad_profile_" + std::to_string(::getpid()) + ".xml");
  {
    std::ofstream out(bad);
    out << "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
           "<NetworkInterface name=\"vantage_no_such_if0\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General></Domain></CycloneDDS>\n";
  }
  expect_start_error("file://" + bad.string(), test_domain(true));
  std::filesystem::remove(bad);
}

// CPU set of thread `tid` of this process, as /proc prints it ("0", "0-1", ...).
std::string cpus_allowed(const std::string& tid) {
  std::ifstream status("/proc/self/task/" + tid + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("Cpus_allowed_list:", 0) == 0)
      return line.substr(line.find_first_not_of(" \t", 18));
  }
  return "";
}

// telemetry.cpu pins the hub thread and every thread DDS starts for it, and leaves the caller's
// CPU set alone; a CPU the machine lacks is a one-line error naming the key.
TEST(TelemetryHub, CpuPinsTheHubAndDdsThreadsButNotTheCaller) {
  use_loopback_profile();
  std::set<std::string> before;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) {
    before.insert(e.path().filename().string());
  }
  const std::string caller_cpus = cpus_allowed(std::to_string(::gettid()));
  TelemetryConfig config = fast_config(test_domain());
  config.cpu = runtime::cpu_count() - 1;
  {
    TelemetryHub hub(config);
    Reporter reporter = hub.make_reporter("pinned");
    ASSERT_TRUE(reporter.report(camera_pose(1)));
    ASSERT_TRUE(hub.flush(5.0));
    EXPECT_EQ(hub.stats().written[0], 1u);
    std::size_t started = 0;
    bool saw_hub = false;
    for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) {
      const std::string tid = e.path().filename().string();
      if (before.count(tid) != 0) continue;
      std::ifstream comm("/proc/self/task/" + tid + "/comm");
      std::string name;
      std::getline(comm, name);
      saw_hub = saw_hub || name == kHubThreadName;
      ++started;
      EXPECT_EQ(cpus_allowed(tid), std::to_string(config.cpu)) << "thread " << name;
    }
    EXPECT_TRUE(saw_hub);
    EXPECT_GE(started, 3u) << "the hub and DDS's receive and event threads at least";
    EXPECT_EQ(cpus_allowed(std::to_string(::gettid())), caller_cpus);
  }
  config.cpu = runtime::cpu_count() + 5;
  try {
    TelemetryHub hub(config);
    ADD_FAILURE() << "no error for CPU " << config.cpu;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("telemetry.cpu: cannot run on CPU ", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_EQ(cpus_allowed(std::to_string(::gettid())), caller_cpus);
}

// A report to a sleeping hub must wake it: with nothing pending the hub sleeps without a time
// limit, so a lost wake-up would leave a sample unwritten for good. Each report comes right after
// the previous write, i.e. while the hub is on its way to sleep (the racy window), after a
// varying pause; some find a rate-limited sample pending (the hub then polls instead).
TEST(TelemetryHub, EveryReportWakesASleepingHub) {
  use_loopback_profile();
  TelemetryConfig config = fast_config(test_domain());
  config.camera_pose_rate_hz = 10000;
  config.drain_period_s = 0.1;  // the slowest poll: only a wake-up makes progress quickly
  ASSERT_TRUE(config.wake_on_report);
  TelemetryHub hub(config);
  Reporter reporter = hub.make_reporter("wake");
  constexpr std::uint64_t kReports = 3000;
  for (std::uint64_t k = 1; k <= kReports; ++k) {
    const auto pause = Clock::now() + std::chrono::microseconds(k % 11 * 3);
    while (Clock::now() < pause) {
    }
    ASSERT_TRUE(reporter.report(camera_pose(k)));
    // Not a timing requirement: a generous bound so that a lost wake-up fails instead of hanging.
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (true) {
      const HubStats s = hub.stats();
      if (s.written[0] + s.superseded >= k) break;
      ASSERT_LT(Clock::now(), deadline) << "report " << k << " never reached the hub";
      std::this_thread::yield();
    }
  }
  EXPECT_EQ(hub.stats().dropped, 0u);
}

// With wake_on_report and nothing pending the hub thread sleeps until woken: no polling, no CPU.
// With wake_on_report == false it polls every drain_period_s.
TEST(TelemetryHub, IdleHubSleepsUntilAReportUnlessPolling) {
  use_loopback_profile();
  for (const bool wake : {true, false}) {
    TelemetryConfig config = fast_config(test_domain());
    config.wake_on_report = wake;
    config.drain_period_s = 1e-3;
    TelemetryHub hub(config);
    Reporter reporter = hub.make_reporter("idle");
    ASSERT_TRUE(reporter.report(camera_pose(1)));
    ASSERT_TRUE(hub.flush(5.0));
    const std::uint64_t before = hub.stats().wakeups;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const std::uint64_t idle_wakeups = hub.stats().wakeups - before;
    if (wake) {
      EXPECT_EQ(idle_wakeups, 0u);
    } else {
      EXPECT_GT(idle_wakeups, 0u);
    }
    // Either way the next report is written.
    ASSERT_TRUE(reporter.report(camera_pose(2)));
    ASSERT_TRUE(hub.flush(5.0));
    EXPECT_EQ(hub.stats().written[0], 2u) << "wake_on_report " << wake;
  }
}

TEST(Reporter, FullRingNeverBlocksAndCountsDrops) {
  use_loopback_profile();
  TelemetryConfig config = fast_config(test_domain());
  config.drain_period_s = 0.1;  // the hub drains rarely: the ring fills
  TelemetryHub hub(config);
  Reporter reporter = hub.make_reporter("burst", 4);

  constexpr std::uint64_t kReports = 10000;
  std::uint64_t rejected = 0;
  const auto start = Clock::now();
  for (std::uint64_t k = 0; k < kReports; ++k) rejected += !reporter.report(camera_pose(k));
  const double elapsed_s = seconds_since(start);
  // A push that waited for the hub would take ~0.1 s per 4 samples.
  EXPECT_LT(elapsed_s, 1.0);
  EXPECT_GT(rejected, 0u);
  EXPECT_EQ(reporter.dropped(), rejected);

  ASSERT_TRUE(hub.flush(5.0));
  const HubStats stats = hub.stats();
  EXPECT_EQ(stats.dropped, rejected);
  EXPECT_EQ(stats.written[0] + stats.superseded, kReports - rejected);
}

TEST(Reporter, ReportAllocatesNothingInSteadyState) {
  use_loopback_profile();
  TelemetryHub hub(fast_config(test_domain()));
  Reporter reporter = hub.make_reporter("rt", 1024);
  Reporter unconnected;
  const CameraPoseSample pose = camera_pose();
  const MapStatsSample map = map_stats();
  const ViewSelectionStatsSample view = view_selection();
  const ComponentTimingSample timing = component_timing("mapping");

  // The counter works: an allocation on this thread is seen.
  t_counting = true;
  auto probe = std::make_unique<int>(1);
  t_counting = false;
  ASSERT_EQ(g_allocations.load(), 1u);
  g_allocations = 0;

  for (int k = 0; k < 100; ++k) reporter.report(pose);  // warm-up
  ASSERT_TRUE(hub.flush(5.0));

  std::uint64_t accepted = 0;
  t_counting = true;
  for (int k = 0; k < 20000; ++k) {
    accepted += reporter.report(pose);
    accepted += reporter.report(map);
    accepted += reporter.report(view);
    accepted += reporter.report(timing);
    accepted += unconnected.report(pose);
  }
  t_counting = false;
  EXPECT_EQ(g_allocations.load(), 0u);
  EXPECT_GT(accepted, 20000u);
}

TEST(Reporter, MayOutliveItsHub) {
  use_loopback_profile();
  Reporter reporter;
  {
    TelemetryHub hub(fast_config(test_domain()));
    reporter = hub.make_reporter("late", 2);
  }
  EXPECT_TRUE(reporter.report(camera_pose()));
  EXPECT_TRUE(reporter.report(camera_pose()));
  EXPECT_FALSE(reporter.report(camera_pose()));  // nobody drains any more
  EXPECT_EQ(reporter.dropped(), 1u);
}

}  // namespace
}  // namespace vantage::telemetry
