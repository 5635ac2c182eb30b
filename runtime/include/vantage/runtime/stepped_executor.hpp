#pragma once
// SteppedExecutor: deterministic discrete-event execution on a virtual clock, one thread.
//
// Semantics (times are virtual seconds, held internally as integer nanoseconds):
//  - A step of component C that starts at time t reads C's inputs as they are at t, runs C's
//    step() to completion (physically), and occupies C for a duration d. d is, in order of
//    precedence: what the step passed to Context::report_duration_s(), the ScheduleConfig's
//    modeled_duration_s (if >= 0), or the measured wall time of the call (only this last case
//    is not deterministic). A step that returns false (found no work) and reports nothing takes
//    zero time.
//  - Whatever C pushes during that step becomes visible to its consumers at t + d (outputs are
//    staged and flushed when the step completes). A reject-policy push answers as it would at
//    the time of the push; drop_oldest and latest pushes always succeed.
//  - Periodic components (period_s > 0) are activated at k * period_s. If a step ends after the
//    next activation, that is an overrun and the component resumes at the first activation at or
//    after the end of the step. Data-driven components (period_s == 0) are ready again at the end
//    of a step that did work or during which their inputs received data; otherwise they wait
//    until data is delivered to one of their inputs, and are ready at that delivery time.
//    Every component is ready at t = 0.
//  - The executor repeatedly takes the earliest event time t; at t it first completes the steps
//    ending at t (flushing their outputs, in graph order), then starts every ready component
//    whose start time is t, in graph order. So a closed loop camera → mapping → planning →
//    execution → camera advances by each component's duration, with data flowing at step ends.
//  - A step with d == 0 completes at its start time, before any later event; a component that
//    always does work with zero duration would keep the clock from advancing (avoid that).
//  - Same graph, same configs and same inputs (seeds) ⇒ the same sequence of steps and values,
//    bit for bit, as long as every duration is modeled or reported.
// Stops: stop predicate (checked after each event time), Context::request_stop(), the virtual
// deadline (the clock never passes it), a step limit, SIGINT/SIGTERM, no more events
// (kQuiescent), or an exception (kFailed). Then every component's shutdown() runs once, in graph
// order; outputs of steps still in progress are discarded.
#include <cstdint>
#include <functional>
#include <vector>

#include "vantage/runtime/graph.hpp"
#include "vantage/runtime/run_result.hpp"

namespace vantage::runtime {

struct SteppedExecutorConfig {
  double max_virtual_time_s = 0.0;       // virtual deadline in seconds; 0: none
  std::uint64_t max_steps = 0;           // total step() calls; 0: no limit
  std::size_t duration_samples = 65536;  // step durations kept per component for p99
};

// One step, as the observer sees it.
struct StepRecord {
  std::uint64_t sequence = 0;  // 0, 1, 2, ... over the run
  std::size_t component = 0;   // graph index
  double start_s = 0.0;        // virtual start time
  double end_s = 0.0;          // virtual end time (outputs visible then)
  bool did_work = false;
  friend bool operator==(const StepRecord&, const StepRecord&) = default;
};

class SteppedExecutor {
 public:
  // Takes ownership of the graph. Throws std::invalid_argument on a bad config.
  explicit SteppedExecutor(Graph graph, SteppedExecutorConfig config = {});
  SteppedExecutor(const SteppedExecutor&) = delete;
  SteppedExecutor& operator=(const SteppedExecutor&) = delete;

  using StopPredicate = std::function<bool(double now_s)>;
  using StepObserver = std::function<void(const StepRecord&)>;

  // Called after every step (on the run() thread).
  void set_step_observer(StepObserver observer) { observer_ = std::move(observer); }

  // Runs to a stop condition; call at most once (again: std::logic_error).
  RunResult run(const StopPredicate& stop_when = {});

  // The virtual clock in seconds (during a step: that step's start time).
  double now_s() const noexcept { return static_cast<double>(now_ns_) * 1e-9; }
  Graph& graph() noexcept { return graph_; }

 private:
  struct Slot;
  Graph graph_;
  SteppedExecutorConfig config_;
  StepObserver observer_;
  std::int64_t now_ns_ = 0;
  bool ran_ = false;
};

}  // namespace vantage::runtime
