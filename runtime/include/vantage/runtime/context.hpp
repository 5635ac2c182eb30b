#pragma once
// Context: what an executor tells a component during one step (time, durations) and what the
// component may tell it back (a virtual duration for this step, a stop request).
//
// Thread safety: a Context belongs to one component and is only touched by the thread that steps
// that component; it is valid only during step().
#include <chrono>
#include <cstdint>
#include <string>

namespace vantage::runtime {

class Context {
 public:
  // Time at the start of this step, in seconds. SteppedExecutor: the virtual clock.
  // ThreadedExecutor: steady-clock seconds since the run started.
  double now_s() const noexcept { return now_s_; }
  // True under the SteppedExecutor (now_s() is virtual time).
  bool is_virtual_time() const noexcept { return virtual_time_; }
  // The component's modeled step duration from its ScheduleConfig, in seconds; negative when
  // none is configured (the executor then uses the measured wall time).
  double modeled_duration_s() const noexcept { return modeled_duration_s_; }
  // Wall-clock seconds since this step started (steady clock), for components that measure
  // their own work and report it.
  double wall_elapsed_s() const noexcept {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  }
  // Reports how long this step takes, in seconds (>= 0). SteppedExecutor: this becomes the
  // step's virtual duration (overriding modeled_duration_s()), so outputs become visible at
  // now_s() + duration_s. ThreadedExecutor: ignored for scheduling. Negative values are ignored.
  void report_duration_s(double duration_s) noexcept {
    if (duration_s >= 0.0) reported_duration_s_ = duration_s;
  }
  // Number of steps of this component before this one.
  std::uint64_t step_index() const noexcept { return step_index_; }
  // Asks the executor to end the run after this step (RunStatus::kStopped).
  void request_stop() noexcept { stop_requested_ = true; }
  const std::string& component_name() const noexcept { return *name_; }

 private:
  friend class ThreadedExecutor;
  friend class SteppedExecutor;
  friend class ContextAccess;

  double now_s_ = 0.0;
  bool virtual_time_ = false;
  double modeled_duration_s_ = -1.0;
  double reported_duration_s_ = -1.0;
  std::uint64_t step_index_ = 0;
  bool stop_requested_ = false;
  std::chrono::steady_clock::time_point wall_start_{};
  const std::string* name_ = nullptr;
};

// For tests of single components: builds a Context by hand.
class ContextAccess {
 public:
  static Context make(const std::string& name, double now_s, bool virtual_time = true,
                      double modeled_duration_s = -1.0) {
    Context c;
    c.name_ = &name;
    c.now_s_ = now_s;
    c.virtual_time_ = virtual_time;
    c.modeled_duration_s_ = modeled_duration_s;
    c.wall_start_ = std::chrono::steady_clock::now();
    return c;
  }
  static double reported_duration_s(const Context& c) { return c.reported_duration_s_; }
  static bool stop_requested(const Context& c) { return c.stop_requested_; }
};

}  // namespace vantage::runtime
