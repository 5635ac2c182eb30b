// bench_telemetry: what telemetry costs a component, and how fast it reaches another process.
//
//  1. report cost: Reporter::report(CameraPoseSample) on the calling thread while the hub thread
//     drains and publishes (median over batches of the mean per call, and p99 of the batch means).
//  2. end-to-end latency: a forked child process subscribes to vantage/camera_pose on the loopback
//     profile; the parent reports a pose at 100 Hz whose stamp_s is CLOCK_MONOTONIC at report
//     time; the child computes receive time - stamp (same host: one monotonic clock). This covers
//     ring -> hub thread -> DDS write -> loopback -> the child's waitset -> take.
//     Each of these 100 Hz reports finds the hub asleep and wakes it, so their own cost (timed
//     one by one) is the cost of a waking report.
//  3. the hub thread's CPU: on-CPU time and wake-ups (from /proc/self/task/<hub>/schedstat)
//     during the 100 Hz stream and during 1 s with nothing reported.
//
// Usage: bench_telemetry [--samples N] [--domain D] [--poll] [--drain-period S] [--cpu C]
//                        [--dump FILE]
// (defaults: 1000 samples at 100 Hz, domain 230, reports wake the hub; --poll: the hub polls
// every drain period instead, wake_on_report = false; --cpu: the hub's telemetry.cpu and the
// child's --cpu, default 0, -1 leaves both unpinned; --dump: the latencies, one per line)
// Final lines: summary: report_cost_us, e2e_latency_p50_us, e2e_latency_p99_us.
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <dirent.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.hpp"
#include "vantage/runtime/cpu_affinity.hpp"
#include "vantage/telemetry/telemetry_hub.hpp"
#include "vantage/telemetry/telemetry_subscriber.hpp"

namespace {

using namespace vantage::telemetry;
using vantage::perf::percentile;

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The hub thread's id, found by its name (0 if not found).
long find_hub_thread() {
  long found = 0;
  if (DIR* dir = opendir("/proc/self/task")) {
    while (const dirent* e = readdir(dir)) {
      if (e->d_name[0] == '.') continue;
      std::ifstream comm(std::string("/proc/self/task/") + e->d_name + "/comm");
      std::string name;
      if (std::getline(comm, name) && name == kHubThreadName) found = std::atol(e->d_name);
    }
    closedir(dir);
  }
  return found;
}

// On-CPU time (ns) and number of times a thread was scheduled in (~ wake-ups).
struct ThreadCpu {
  double on_cpu_ns = 0.0;
  double slices = 0.0;
};
ThreadCpu thread_cpu(long tid) {
  ThreadCpu c;
  std::ifstream in("/proc/self/task/" + std::to_string(tid) + "/schedstat");
  double wait_ns = 0.0;
  in >> c.on_cpu_ns >> wait_ns >> c.slices;
  return c;
}

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void print_hub_cpu(const char* what, long tid, const ThreadCpu& a, const ThreadCpu& b,
                   double seconds) {
  if (tid == 0) return;
  std::printf("hub thread %s: %.0f us CPU per s (%.2f %% of a core), %.0f wake-ups per s\n", what,
              (b.on_cpu_ns - a.on_cpu_ns) / 1e3 / seconds,
              (b.on_cpu_ns - a.on_cpu_ns) / 1e7 / seconds, (b.slices - a.slices) / seconds);
}

constexpr int kWarmup = 50;  // samples (0.5 s) before measuring: discovery, first-touch

// Child: receive poses tagged with `tag`, record latency of iterations kWarmup .. kWarmup+n-1,
// write them (as doubles, seconds) to `fd`. Exits 0 on success.
[[noreturn]] void run_child(int fd, int domain, int cpu, double tag, int n, double timeout_s) {
  int rc = 0;
  try {
    // Like `vantage telemetry --cpu`: this thread and DDS's threads on the hub's CPU.
    const vantage::runtime::ScopedCpuPin pin(cpu, "bench_telemetry child: --cpu");
    TelemetrySubscriber sub(domain, {Topic::kCameraPose});
    std::vector<double> latencies;
    latencies.reserve(static_cast<std::size_t>(n));
    std::vector<AnySample> batch;
    const double start = monotonic_s();
    while (monotonic_s() - start < timeout_s) {
      batch.clear();
      sub.wait(batch, 0.1);
      const double now = monotonic_s();
      bool last = false;
      for (const AnySample& s : batch) {
        const auto& pose = std::get<CameraPoseSample>(s);
        if (pose.qx != tag) continue;
        if (pose.iteration >= static_cast<std::uint64_t>(kWarmup) &&
            pose.iteration < static_cast<std::uint64_t>(kWarmup + n)) {
          latencies.push_back(now - pose.stamp_s);
        }
        last = last || pose.iteration + 1 >= static_cast<std::uint64_t>(kWarmup + n);
      }
      if (last) break;
    }
    const std::size_t count = latencies.size();
    if (write(fd, &count, sizeof count) != sizeof count) rc = 1;
    const auto bytes = static_cast<ssize_t>(count * sizeof(double));
    if (count > 0 && write(fd, latencies.data(), static_cast<std::size_t>(bytes)) != bytes) rc = 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_telemetry child: %s\n", e.what());
    rc = 2;
  }
  close(fd);
  std::_Exit(rc);
}

bool read_all(int fd, void* data, std::size_t bytes) {
  auto* p = static_cast<char*>(data);
  while (bytes > 0) {
    const ssize_t got = read(fd, p, bytes);
    if (got <= 0) return false;
    p += got;
    bytes -= static_cast<std::size_t>(got);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int samples = 1000;
  int domain = 230;
  double drain_period_s = TelemetryConfig{}.drain_period_s;
  bool poll = false;
  // The hub's telemetry.cpu and the subscriber's --cpu; -1: neither pinned. Default 0: one
  // housekeeping CPU for DDS on both sides, as docs/telemetry.md recommends.
  int cpu = 0;
  std::string dump_path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--poll") {
      poll = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_telemetry: %s needs a value\n", argv[i]);
      return 2;
    }
    ++i;
    if (arg == "--samples") {
      samples = std::max(10, std::atoi(argv[i]));
    } else if (arg == "--domain") {
      domain = std::atoi(argv[i]);
    } else if (arg == "--drain-period") {
      drain_period_s = std::atof(argv[i]);
    } else if (arg == "--cpu") {
      cpu = std::atoi(argv[i]);
    } else if (arg == "--dump") {
      dump_path = argv[i];
    } else {
      std::fprintf(stderr,
                   "usage: bench_telemetry [--samples N] [--domain D] [--poll] "
                   "[--drain-period S] [--cpu C] [--dump FILE]\n");
      return 2;
    }
  }
  // The loopback profile unless the caller chose one (`make bench` exports it too).
  setenv("CYCLONEDDS_URI", "file://" VANTAGE_SOURCE_DIR "/config/dds/loopback.xml", 0);
  const double tag = static_cast<double>(getpid());
  constexpr double kRateHz = 100.0;

  // Fork before this process starts DDS or any thread.
  int fds[2];
  if (pipe(fds) != 0) {
    std::perror("pipe");
    return 1;
  }
  const double run_s = (kWarmup + samples) / kRateHz;
  const pid_t child = fork();
  if (child < 0) {
    std::perror("fork");
    return 1;
  }
  if (child == 0) {
    close(fds[0]);
    run_child(fds[1], domain, cpu, tag, samples, run_s + 10.0);
  }
  close(fds[1]);

  TelemetryConfig config;
  config.domain_id = domain;
  config.drain_period_s = drain_period_s;
  config.wake_on_report = !poll;
  config.camera_pose_rate_hz = 1000.0;  // a cap above the 100 Hz stream: no sample is held back
  config.cpu = cpu;
  TelemetryHub hub(config);
  std::printf(
      "bench_telemetry: CYCLONEDDS_URI=%s domain=%d DDS on CPU %s (reporter not pinned), %s\n",
      std::getenv("CYCLONEDDS_URI"), domain, cpu >= 0 ? std::to_string(cpu).c_str() : "any",
      poll ? ("hub polls, drain_period_s=" + std::to_string(drain_period_s)).c_str()
           : "reports wake the hub");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the hub thread names itself
  const long hub_tid = find_hub_thread();

  // --- 2. end-to-end latency at 100 Hz (run first: the child is waiting). Tail of 50 extra
  // samples in case the last ones are lost (best-effort).
  std::vector<double> waking_ns;  // cost of each measured 100 Hz report (it wakes the hub)
  ThreadCpu stream_cpu0, stream_cpu1;
  double stream_t0 = 0.0, stream_t1 = 1.0;
  {
    Reporter reporter = hub.make_reporter("bench-e2e");
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / kRateHz));
    auto next = std::chrono::steady_clock::now();
    int status = 0;
    for (int k = 0; k < kWarmup + samples + 50; ++k) {
      std::this_thread::sleep_until(next);
      next += period;
      if (k == kWarmup) {
        stream_cpu0 = thread_cpu(hub_tid);
        stream_t0 = monotonic_s();
      }
      CameraPoseSample pose;
      pose.iteration = static_cast<std::uint64_t>(k);
      pose.qx = tag;
      pose.stamp_s = monotonic_s();
      reporter.report(pose);
      const double reported = monotonic_s();
      if (k >= kWarmup && k < kWarmup + samples) {
        waking_ns.push_back(1e9 * (reported - pose.stamp_s));
        if (k + 1 == kWarmup + samples) {
          stream_cpu1 = thread_cpu(hub_tid);
          stream_t1 = monotonic_s();
        }
      }
      if (k >= kWarmup + samples && waitpid(child, &status, WNOHANG) == child) break;
    }
  }
  std::size_t count = 0;
  std::vector<double> latencies;
  if (read_all(fds[0], &count, sizeof count)) {
    latencies.resize(count);
    if (count > 0 && !read_all(fds[0], latencies.data(), count * sizeof(double))) latencies.clear();
  }
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  for (double& l : latencies) l *= 1e6;  // us
  if (!dump_path.empty()) {
    // One latency (us) per line, in the order received: shows whether the tail is spread out or
    // comes in bursts.
    std::ofstream dump(dump_path);
    for (double l : latencies) dump << l << '\n';
  }

  // --- 1. report cost on the caller's thread, hub draining concurrently.
  std::vector<double> batch_ns;
  {
    Reporter reporter = hub.make_reporter("bench-cost", 4096);
    constexpr int kBatch = 256;
    CameraPoseSample pose;
    std::uint64_t rejected = 0;
    for (int b = 0; b < 2000; ++b) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < kBatch; ++k) {
        pose.iteration = static_cast<std::uint64_t>(k);
        rejected += !reporter.report(pose);
      }
      const auto t1 = std::chrono::steady_clock::now();
      batch_ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / kBatch);
      std::this_thread::sleep_for(std::chrono::microseconds(200));  // let the hub drain
    }
    std::printf("report: %zu batches of %d, rejected %llu (ring full)\n", batch_ns.size(), kBatch,
                static_cast<unsigned long long>(rejected));
  }

  // --- 3. the hub thread idle: nothing reported for 1 s.
  hub.flush();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const ThreadCpu idle_cpu0 = thread_cpu(hub_tid);
  const double idle_process0 = process_cpu_s();
  const double idle_t0 = monotonic_s();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const ThreadCpu idle_cpu1 = thread_cpu(hub_tid);
  const double idle_s = monotonic_s() - idle_t0;
  const double idle_process_us = (process_cpu_s() - idle_process0) * 1e6 / idle_s;

  const double cost_p50_ns = percentile(batch_ns, 0.5);
  const double cost_p99_ns = percentile(batch_ns, 0.99);
  std::printf("report cost: median %.1f ns, p99 %.1f ns (mean per call within a batch)\n",
              cost_p50_ns, cost_p99_ns);
  std::printf(
      "report cost at 100 Hz (finds the hub asleep, wakes it): median %.1f ns, p99 %.1f ns, "
      "max %.1f ns\n",
      percentile(waking_ns, 0.5), percentile(waking_ns, 0.99), percentile(waking_ns, 1.0));
  print_hub_cpu("during the 100 Hz stream", hub_tid, stream_cpu0, stream_cpu1,
                stream_t1 - stream_t0);
  print_hub_cpu("idle (nothing reported)", hub_tid, idle_cpu0, idle_cpu1, idle_s);
  std::printf("whole process idle (hub + Cyclone's threads): %.0f us CPU per s\n", idle_process_us);
  std::printf(
      "e2e latency (report -> other process, 100 Hz): %zu/%d samples, min %.1f us, "
      "p50 %.1f us, p90 %.1f us, p99 %.1f us, max %.1f us\n",
      latencies.size(), samples, percentile(latencies, 0.0), percentile(latencies, 0.5),
      percentile(latencies, 0.9), percentile(latencies, 0.99), percentile(latencies, 1.0));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || latencies.empty()) {
    std::fprintf(stderr, "bench_telemetry: the subscriber process failed (status %d)\n", status);
    return 1;
  }
  std::printf("summary: report_cost_us = %.4f\n", cost_p50_ns / 1000.0);
  std::printf("summary: e2e_latency_p50_us = %.1f\n", percentile(latencies, 0.5));
  std::printf("summary: e2e_latency_p99_us = %.1f\n", percentile(latencies, 0.99));
  return 0;
}
