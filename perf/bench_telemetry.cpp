// bench_telemetry: what telemetry costs a component, and how fast it reaches another process.
//
//  1. report cost: Reporter::report(CameraPoseSample) on the calling thread while the hub thread
//     drains and publishes (median over batches of the mean per call, and p99 of the batch means).
//  2. end-to-end latency: a forked child process subscribes to vantage/camera_pose on the loopback
//     profile; the parent reports a pose at 100 Hz whose stamp_s is CLOCK_MONOTONIC at report
//     time; the child computes receive time - stamp (same host: one monotonic clock). This covers
//     ring -> hub thread -> DDS write -> loopback -> the child's waitset -> take.
//
// Usage: bench_telemetry [--samples N] [--domain D] [--drain-period S]
// (defaults: 1000 samples at 100 Hz, domain 230, the hub's default drain period)
// Final lines: summary: report_cost_us, e2e_latency_p50_us, e2e_latency_p99_us.
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "vantage/telemetry/telemetry_hub.hpp"
#include "vantage/telemetry/telemetry_subscriber.hpp"

namespace {

using namespace vantage::telemetry;

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

constexpr int kWarmup = 50;  // samples (0.5 s) before measuring: discovery, first-touch

// Child: receive poses tagged with `tag`, record latency of iterations kWarmup .. kWarmup+n-1,
// write them (as doubles, seconds) to `fd`. Exits 0 on success.
[[noreturn]] void run_child(int fd, int domain, double tag, int n, double timeout_s) {
  int rc = 0;
  try {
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
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--samples") {
      samples = std::max(10, std::atoi(argv[i + 1]));
    } else if (arg == "--domain") {
      domain = std::atoi(argv[i + 1]);
    } else if (arg == "--drain-period") {
      drain_period_s = std::atof(argv[i + 1]);
    } else {
      std::fprintf(stderr,
                   "usage: bench_telemetry [--samples N] [--domain D] [--drain-period S]\n");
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
    run_child(fds[1], domain, tag, samples, run_s + 10.0);
  }
  close(fds[1]);

  TelemetryConfig config;
  config.domain_id = domain;
  config.drain_period_s = drain_period_s;
  config.camera_pose_rate_hz = 1000.0;  // a cap above the 100 Hz stream: no sample is held back
  TelemetryHub hub(config);
  std::printf("bench_telemetry: CYCLONEDDS_URI=%s domain=%d drain_period_s=%g\n",
              std::getenv("CYCLONEDDS_URI"), domain, config.drain_period_s);

  // --- 2. end-to-end latency at 100 Hz (run first: the child is waiting). Tail of 50 extra
  // samples in case the last ones are lost (best-effort).
  {
    Reporter reporter = hub.make_reporter("bench-e2e");
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / kRateHz));
    auto next = std::chrono::steady_clock::now();
    int status = 0;
    for (int k = 0; k < kWarmup + samples + 50; ++k) {
      std::this_thread::sleep_until(next);
      next += period;
      CameraPoseSample pose;
      pose.iteration = static_cast<std::uint64_t>(k);
      pose.qx = tag;
      pose.stamp_s = monotonic_s();
      reporter.report(pose);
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

  const double cost_p50_ns = percentile(batch_ns, 0.5);
  const double cost_p99_ns = percentile(batch_ns, 0.99);
  std::printf("report cost: median %.1f ns, p99 %.1f ns (mean per call within a batch)\n",
              cost_p50_ns, cost_p99_ns);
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
