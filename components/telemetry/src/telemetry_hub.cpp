#include "vantage/telemetry/telemetry_hub.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>

#include "dds_support.hpp"
#include "vantage/runtime/cpu_affinity.hpp"

#if defined(__linux__)
#include <linux/futex.h>
#include <pthread.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>
#else
#include <thread>
#endif

namespace vantage::telemetry {

namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds_to_duration(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

dds_duration_t seconds_to_dds(double s) {
  if (!(s > 0.0)) return 0;
  if (s > 1e9) return DDS_INFINITY;
  return static_cast<dds_duration_t>(s * 1e9);
}

// The ring topics, indexed like ReportItem's alternatives.
constexpr Topic kRingTopics[kRingTopicCount] = {Topic::kCameraPose, Topic::kMapStats,
                                                Topic::kViewSelectionStats, Topic::kComponentTiming,
                                                Topic::kObjectStats};

}  // namespace

namespace detail {

#if defined(__linux__)
void Doorbell::ring() noexcept {
  sequence.fetch_add(1, std::memory_order_release);
  // At most one thread (the hub) ever waits on the word.
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&sequence), FUTEX_WAKE_PRIVATE, 1, nullptr,
          nullptr, 0);
}

void Doorbell::wait(std::uint32_t seen, double timeout_s) noexcept {
  // std::atomic<std::uint32_t> is a plain 32-bit word (as libstdc++'s own atomic wait assumes).
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  timespec ts{};
  const timespec* timeout = nullptr;
  if (timeout_s >= 0.0) {
    const double t = std::min(timeout_s, 1e6);
    ts.tv_sec = static_cast<std::time_t>(t);
    ts.tv_nsec = static_cast<long>((t - static_cast<double>(ts.tv_sec)) * 1e9);
    timeout = &ts;
  }
  // Returns at once (EAGAIN) if the word already changed; EINTR and spurious returns are fine:
  // the caller re-checks everything before sleeping again.
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&sequence), FUTEX_WAIT_PRIVATE, seen, timeout,
          nullptr, 0);
}
#else
// Portable fallback without a futex: the hub checks the sequence word every 100 us.
void Doorbell::ring() noexcept {
  sequence.fetch_add(1, std::memory_order_release);
}

void Doorbell::wait(std::uint32_t seen, double timeout_s) noexcept {
  const auto start = Clock::now();
  const double limit_s = timeout_s >= 0.0 ? timeout_s : 1e9;
  while (sequence.load(std::memory_order_acquire) == seen &&
         std::chrono::duration<double>(Clock::now() - start).count() < limit_s) {
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}
#endif

}  // namespace detail

// DDS entities plus the hub thread's pending state (touched by the hub thread only, except the
// run-summary writer, which publish_run_summary uses from the caller's thread: DDS entities are
// thread-safe).
struct TelemetryHub::Dds {
  detail::DdsEntity participant;
  dds_entity_t writers[kTopicCount] = {};

  struct Pending {
    bool has = false;
    ReportItem item;
    Clock::time_point next_allowed{};
  };
  Pending pending[kRingTopicCount];  // per ring topic but component timing (its slot unused)
  std::map<std::string, Pending, std::less<>> timing;  // per component name
  Clock::duration period[kRingTopicCount] = {};        // per ring topic
};

std::uint64_t TelemetryHub::participants_created() noexcept {
  return detail::participants_created_count();
}

TelemetryHub::TelemetryHub(const TelemetryConfig& config) : config_(config) {
  if (!config_.enabled) return;  // no DDS call at all
  const double rates[kRingTopicCount] = {config_.camera_pose_rate_hz, config_.map_stats_rate_hz,
                                         config_.view_selection_rate_hz, config_.timing_rate_hz,
                                         config_.object_stats_rate_hz};
  for (double r : rates) {
    if (!(r > 0.0)) throw std::invalid_argument("telemetry: publish rates must be > 0 Hz");
  }
  if (!(config_.drain_period_s > 0.0)) {
    throw std::invalid_argument("telemetry: drain_period_s must be > 0");
  }

  auto dds = std::make_unique<Dds>();
  for (std::size_t i = 0; i < kRingTopicCount; ++i)
    dds->period[i] = seconds_to_duration(1.0 / rates[i]);
  {
    // The threads DDS starts for the domain inherit this thread's CPU set.
    const runtime::ScopedCpuPin pin(config_.cpu, "telemetry.cpu");
    dds->participant = detail::create_participant(config_.domain_id);
  }
  const dds_entity_t participant = dds->participant.get();
  for (Topic topic : all_topics()) {
    const dds_entity_t t = dds_create_topic(participant, detail::descriptor(topic),
                                            topic_name(topic), nullptr, nullptr);
    if (t < 0) {
      detail::throw_start_error(config_.domain_id,
                                std::string("dds_create_topic ") + topic_name(topic), t);
    }
    dds_qos_t* qos = detail::writer_qos(topic);
    const dds_entity_t w = dds_create_writer(participant, t, qos, nullptr);
    dds_delete_qos(qos);
    if (w < 0) {
      detail::throw_start_error(config_.domain_id,
                                std::string("dds_create_writer ") + topic_name(topic), w);
    }
    dds->writers[static_cast<int>(topic)] = w;
  }
  dds_ = std::move(dds);
  doorbell_ = std::make_shared<detail::Doorbell>(config_.wake_on_report);
  thread_ = std::thread([this] { run(); });
}

TelemetryHub::~TelemetryHub() {
  if (thread_.joinable()) {
    {
      std::lock_guard lock(wake_mutex_);
      stop_ = true;
    }
    doorbell_->ring();
    thread_.join();
  }
  dds_.reset();  // deletes the participant and everything under it
}

Reporter TelemetryHub::make_reporter(std::string name, std::size_t capacity) {
  if (!config_.enabled) return Reporter();
  auto channel = std::make_shared<detail::Channel>(std::move(name), capacity, doorbell_);
  std::lock_guard lock(channels_mutex_);
  channels_.push_back(channel);
  return Reporter(std::move(channel));
}

bool TelemetryHub::flush(double timeout_s) {
  if (!config_.enabled) return true;
  std::unique_lock lock(wake_mutex_);
  const std::uint64_t id = ++flush_requested_;
  doorbell_->ring();
  return flushed_cv_.wait_for(lock, seconds_to_duration(timeout_s),
                              [&] { return flush_done_ >= id; });
}

bool TelemetryHub::publish_run_summary(const RunSummarySample& summary, double timeout_s) {
  if (!config_.enabled) return true;
  const Clock::time_point start = Clock::now();
  flush(timeout_s);
  vantage_RunSummary d{};
  detail::to_dds(summary, d);
  const dds_entity_t writer = dds_->writers[static_cast<int>(Topic::kRunSummary)];
  if (dds_write(writer, &d) < 0) {
    write_errors_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  run_summaries_.fetch_add(1, std::memory_order_relaxed);
  const double left_s = timeout_s - std::chrono::duration<double>(Clock::now() - start).count();
  return dds_wait_for_acks(writer, seconds_to_dds(std::max(left_s, 1e-3))) == DDS_RETCODE_OK;
}

HubStats TelemetryHub::stats() const {
  HubStats s;
  for (std::size_t i = 0; i < kRingTopicCount; ++i)
    s.written[i] = written_[i].load(std::memory_order_relaxed);
  s.superseded = superseded_.load(std::memory_order_relaxed);
  s.write_errors = write_errors_.load(std::memory_order_relaxed);
  s.run_summaries = run_summaries_.load(std::memory_order_relaxed);
  s.wakeups = wakeups_.load(std::memory_order_relaxed);
  s.dropped = dropped_retired_.load(std::memory_order_relaxed);
  std::lock_guard lock(channels_mutex_);
  for (const auto& c : channels_) s.dropped += c->ring.dropped();
  return s;
}

void TelemetryHub::run() {
#if defined(__linux__)
  // Wake-ups on time: the default 50 us timer slack would add to every rate-limited sample's
  // latency (and, when polling, to every sample's).
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  pthread_setname_np(pthread_self(), kHubThreadName);  // for top -H, perf, bench_telemetry
  // Checked by the constructor (the same CPU), so this cannot fail.
  if (config_.cpu >= 0) runtime::pin_thread_to_cpu(pthread_self(), config_.cpu);
#endif
  detail::Doorbell& bell = *doorbell_;
  std::unique_lock lock(wake_mutex_);
  while (true) {
    const bool stop = stop_;
    const std::uint64_t flush_id = flush_requested_;
    const bool flushing = flush_id > flush_done_;
    lock.unlock();
    const Clock::time_point due = drain_and_write(/*ignore_rate_limits=*/stop || flushing);
    lock.lock();
    if (flush_id > flush_done_) {
      flush_done_ = flush_id;
      flushed_cv_.notify_all();
    }
    if (stop) break;

    // Nothing pending (everything reported so far is written): with wake_on_report, sleep until
    // a report, flush() or the destructor wakes us; no CPU at all while idle. Samples held back
    // by a rate limit: poll every drain_period_s (reporters do not wake us: they would only
    // supersede the pending sample, and at high report rates every report would pay a futex
    // wake) until the earliest one is due. wake_on_report == false: always poll.
    const bool armed = config_.wake_on_report && due == Clock::time_point::max();
    double timeout_s = config_.drain_period_s;
    if (due != Clock::time_point::max()) {
      timeout_s = std::min(
          timeout_s, std::max(0.0, std::chrono::duration<double>(due - Clock::now()).count()));
    }
    // See detail::Doorbell for why no wake-up is lost.
    const std::uint32_t seen = bell.sequence.load(std::memory_order_acquire);
    if (armed) {
      bell.sleeping.store(true, std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_seq_cst);
      if (rings_nonempty()) {
        bell.sleeping.store(false, std::memory_order_relaxed);
        continue;
      }
      timeout_s = -1.0;  // no time limit
    }
    if (stop_ || flush_requested_ > flush_done_) {
      bell.sleeping.store(false, std::memory_order_relaxed);
      continue;
    }
    lock.unlock();
    if (timeout_s != 0.0) {
      bell.wait(seen, timeout_s);
      wakeups_.fetch_add(1, std::memory_order_relaxed);
    }
    bell.sleeping.store(false, std::memory_order_relaxed);
    lock.lock();
  }
  // Wake any flush() that raced with stop.
  flush_done_ = flush_requested_;
  flushed_cv_.notify_all();
}

bool TelemetryHub::rings_nonempty() const {
  std::lock_guard lock(channels_mutex_);
  for (const auto& c : channels_) {
    if (!c->ring.empty_approx()) return true;
  }
  return false;
}

Clock::time_point TelemetryHub::drain_and_write(bool ignore_rate_limits) {
  Dds& d = *dds_;
  {
    std::lock_guard lock(channels_mutex_);
    for (auto it = channels_.begin(); it != channels_.end();) {
      detail::Channel& channel = **it;
      ReportItem item;
      while (channel.ring.try_pop(item)) {
        if (const auto* timing = std::get_if<ComponentTimingSample>(&item)) {
          const std::string_view name = timing->component.view();
          auto found = d.timing.find(name);
          if (found == d.timing.end())
            found = d.timing.emplace(std::string(name), Dds::Pending{}).first;
          if (found->second.has) superseded_.fetch_add(1, std::memory_order_relaxed);
          found->second.has = true;
          found->second.item = item;
        } else {
          Dds::Pending& p = d.pending[item.index()];
          if (p.has) superseded_.fetch_add(1, std::memory_order_relaxed);
          p.has = true;
          p.item = item;
        }
      }
      // A released reporter (only the hub holds its channel) that is drained goes away.
      if (it->use_count() == 1 && channel.ring.empty_approx()) {
        dropped_retired_.fetch_add(channel.ring.dropped(), std::memory_order_relaxed);
        it = channels_.erase(it);
      } else {
        ++it;
      }
    }
  }

  const Clock::time_point now = Clock::now();
  Clock::time_point due = Clock::time_point::max();
  auto write = [&](Dds::Pending& p) {
    if (!p.has) return;
    if (!ignore_rate_limits && now < p.next_allowed) {
      due = std::min(due, p.next_allowed);
      return;
    }
    const std::size_t index = p.item.index();
    const dds_entity_t writer = d.writers[static_cast<int>(kRingTopics[index])];
    dds_return_t rc = DDS_RETCODE_OK;
    std::visit(
        [&](const auto& sample) {
          using S = std::decay_t<decltype(sample)>;
          if constexpr (std::is_same_v<S, CameraPoseSample>) {
            vantage_CameraPose m{};
            detail::to_dds(sample, m);
            rc = dds_write(writer, &m);
          } else if constexpr (std::is_same_v<S, MapStatsSample>) {
            vantage_MapStats m{};
            detail::to_dds(sample, m);
            rc = dds_write(writer, &m);
          } else if constexpr (std::is_same_v<S, ViewSelectionStatsSample>) {
            vantage_ViewSelectionStats m{};
            detail::to_dds(sample, m);
            rc = dds_write(writer, &m);
          } else if constexpr (std::is_same_v<S, ComponentTimingSample>) {
            vantage_ComponentTiming m{};
            detail::to_dds(sample, m);
            rc = dds_write(writer, &m);
          } else {
            static_assert(std::is_same_v<S, ObjectStatsSample>);
            vantage_ObjectStats m{};
            detail::to_dds(sample, m);
            rc = dds_write(writer, &m);
          }
        },
        p.item);
    if (rc < 0) {
      write_errors_.fetch_add(1, std::memory_order_relaxed);
    } else {
      written_[index].fetch_add(1, std::memory_order_relaxed);
    }
    p.has = false;
    p.next_allowed = now + d.period[index];
  };
  for (Dds::Pending& p : d.pending) write(p);
  for (auto& [name, p] : d.timing) write(p);
  return due;
}

std::size_t report_component_timing(Reporter& reporter,
                                    const std::vector<runtime::ComponentStats>& stats,
                                    double stamp_s) {
  std::size_t taken = 0;
  for (const runtime::ComponentStats& st : stats) {
    ComponentTimingSample t;
    t.component.assign(st.name);
    t.stamp_s = stamp_s;
    t.steps = st.steps;
    t.mean_step_s = st.mean_step_s;
    t.p99_step_s = st.p99_step_s;
    t.max_step_s = st.max_step_s;
    t.overruns = st.overruns;
    t.ring_drops = st.queue_drops;
    t.deadline_misses = st.deadline_misses;
    taken += reporter.report(t) ? 1 : 0;
  }
  return taken;
}

}  // namespace vantage::telemetry
