#pragma once
// What a run of an executor returns: a status value (never an exception for expected outcomes),
// the error of a failed component, and per-component statistics.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vantage::runtime {

enum class RunStatus : std::uint8_t {
  kStopped,      // the stop predicate held, request_stop() or a component's Context::request_stop()
  kDeadline,     // the (wall or virtual) deadline or step limit was reached
  kQuiescent,    // SteppedExecutor: no component can ever be stepped again
  kInterrupted,  // SIGINT / SIGTERM (see stop_signal.hpp)
  kFailed,       // a component threw from step() or shutdown()
};
const char* to_string(RunStatus status);

struct ComponentStats {
  std::string name;
  std::uint64_t steps = 0;       // step() calls
  std::uint64_t busy_steps = 0;  // step() calls that returned true
  // Step durations in seconds: measured wall time (ThreadedExecutor) or the virtual duration
  // used (SteppedExecutor). p99 is over the last `duration_samples` steps.
  double mean_step_s = 0.0;
  double p99_step_s = 0.0;
  double max_step_s = 0.0;
  std::uint64_t overruns = 0;         // periodic steps that ran past their next activation
  std::uint64_t deadline_misses = 0;  // steps longer than ScheduleConfig::deadline_s
  // ThreadedExecutor, periodic components: how late each step began after its activation (s,
  // steady clock; on an ExternalClock, after the tick that reached it arrived): the wake-up
  // latency and the jitter against the schedule.
  double p99_wakeup_latency_s = 0.0;
  double max_wakeup_latency_s = 0.0;
  std::uint64_t queue_drops = 0;  // items dropped on the way into this component's inputs
};

struct RunResult {
  RunStatus status = RunStatus::kStopped;
  std::string failed_component;  // empty unless kFailed
  std::string error;             // "component 'x' failed in step(): message", empty unless kFailed
  int signal = 0;                // the signal number when kInterrupted
  double elapsed_s =
      0.0;  // wall seconds (threaded; external-clock seconds on one), virtual (stepped)
  std::vector<ComponentStats> stats;  // in graph order

  bool ok() const noexcept {
    return status != RunStatus::kFailed && status != RunStatus::kInterrupted;
  }
};

// Process exit code for a result: 0 when ok(), 128 + signal when interrupted, 1 when failed.
int exit_code(const RunResult& result) noexcept;

// A fixed-width table of the statistics, one line per component, durations in microseconds.
std::string format_stats(const RunResult& result);

// Accumulates step durations without allocating after construction. Not thread-safe.
class DurationStats {
 public:
  explicit DurationStats(std::size_t max_samples = 65536);
  void add(double duration_s) noexcept;
  std::uint64_t count() const noexcept { return count_; }
  double mean_s() const noexcept {
    return count_ == 0 ? 0.0 : sum_s_ / static_cast<double>(count_);
  }
  double max_s() const noexcept { return max_s_; }
  // Percentile q in [0, 1] over the retained samples (nearest rank); 0 when empty.
  double percentile_s(double q) const;

 private:
  std::vector<double> samples_;
  std::size_t next_ = 0;
  std::uint64_t count_ = 0;
  double sum_s_ = 0.0;
  double max_s_ = 0.0;
};

}  // namespace vantage::runtime
