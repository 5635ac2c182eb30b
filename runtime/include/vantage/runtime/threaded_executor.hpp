#pragma once
// ThreadedExecutor: one thread per component, real time.
//
// Activation (from each component's ScheduleConfig):
//  - periodic (period_s > 0): stepped at k * period_s after the start (steady clock). A step that
//    ends after its next activation counts an overrun; the missed activations are skipped (the
//    next one is the first grid point after the step ended), never run in a burst.
//  - data-driven (period_s == 0): stepped repeatedly while step() returns true; then the thread
//    sleeps in std::atomic::wait on the component's WakeSignal until a producer delivers into one
//    of its inputs. No busy waiting when idle.
// Every component is stepped once at the start. SCHED_FIFO priority and CPU affinity are applied
// when configured; when the OS refuses, the run continues with default scheduling and prints one
// warning line to stderr.
//
// With an ExternalClock (config.clock), time is the clock's instead of the steady clock's:
// Context::now_s() reads it (absolute clock seconds, 0 until it starts), periodic components wait
// for its first value and are then stepped at k * period_s after it, overruns are judged by it,
// and max_duration_s counts its seconds from its first value.
//
// The run ends when the stop predicate holds, request_stop() is called, a component calls
// Context::request_stop(), the deadline passes, SIGINT/SIGTERM arrives (see stop_signal.hpp), a
// component throws, or a component breaks its ScheduleConfig's fault limits: a step running past
// stall_timeout_s, or max_consecutive_overruns overruns in a row (RunStatus::kFailed, the error
// naming the component; a stalled step is waited for). Then every thread finishes its current step,
// all threads are joined and every component's shutdown() runs exactly once, in graph order, on the
// run() caller's thread.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vantage/runtime/external_clock.hpp"
#include "vantage/runtime/graph.hpp"
#include "vantage/runtime/run_result.hpp"

namespace vantage::runtime {

struct ThreadedExecutorConfig {
  double max_duration_s = 0.0;   // wall-clock deadline in seconds; 0: none
  double poll_period_s = 0.002;  // how often the supervisor checks predicate/signal/deadline
  std::size_t duration_samples = 65536;  // step durations kept per component for p99
  bool apply_realtime = true;            // false: ignore fifo_priority and cpu
  // The time the run follows (e.g. a simulator's clock topic); null: the steady clock.
  std::shared_ptr<const ExternalClock> clock = nullptr;
};

class ThreadedExecutor {
 public:
  // Takes ownership of the graph. Throws std::invalid_argument on a bad config.
  explicit ThreadedExecutor(Graph graph, ThreadedExecutorConfig config = {});
  ThreadedExecutor(const ThreadedExecutor&) = delete;
  ThreadedExecutor& operator=(const ThreadedExecutor&) = delete;
  ~ThreadedExecutor();

  // Seconds since the run started → whether to stop. Called on the run() caller's thread every
  // poll_period_s, concurrently with the component threads: it must only read thread-safe state.
  using StopPredicate = std::function<bool(double elapsed_s)>;

  // Runs until a stop condition (see above); blocks the caller. Call at most once (a second
  // call throws std::logic_error).
  RunResult run(const StopPredicate& stop_when = {});

  // Any thread, also before run(): ends the run with RunStatus::kStopped.
  void request_stop() noexcept;

  // The components (e.g. to read their results after the run).
  Graph& graph() noexcept { return graph_; }

 private:
  struct Worker;
  void worker_main(Worker& worker);
  void stop(RunStatus status, int signal = 0);
  void fail(const std::string& component, const std::string& what, const char* where);
  bool wait_until_or_stopped(std::chrono::steady_clock::time_point deadline);
  // Supervisor: fails the run when a step has run past its stall_timeout_s; true then.
  bool check_stalls(std::chrono::steady_clock::time_point now);
  // Executor time (s): the external clock's, else steady-clock seconds since the start.
  double now_s(std::chrono::steady_clock::time_point now) const;
  void apply_thread_settings();

  Graph graph_;
  ThreadedExecutorConfig config_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> stop_requested_before_run_{false};
  bool ran_ = false;
  std::chrono::steady_clock::time_point start_{};

  std::mutex mutex_;                 // guards the fields below and the condition variables' waits
  std::condition_variable wake_cv_;  // the supervisor waits here
  RunStatus status_ = RunStatus::kStopped;
  bool status_set_ = false;
  int signal_ = 0;
  std::string failed_component_;
  std::string error_;
};

}  // namespace vantage::runtime
