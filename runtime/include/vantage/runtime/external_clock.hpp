#pragma once
// ExternalClock: time that something outside the executor drives, such as a simulator's clock
// topic (ROS's use_sim_time convention): the ThreadedExecutor runs on it when one is configured
// (ThreadedExecutorConfig::clock), so that a controller and a simulated robot in two processes
// agree on time and can both run faster than real time.
//
// Time only moves forward, in the steps the driver gives it; periodic components wake at the
// first step at or after their activation. Before the first advance_to() the clock has not
// started: periodic components wait for it.
// Thread safety: every member may be called from any thread; now_s() and advance_to() are
// lock-free and wait-free.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

namespace vantage::runtime {

class ExternalClock {
 public:
  // Moves time forward to t_s (seconds). Values not after the current time (or not finite) are
  // ignored. Wakes every waiter.
  void advance_to(double t_s) noexcept {
    if (!(t_s < std::numeric_limits<double>::infinity())) return;  // NaN, +inf
    double now = now_s_.load(std::memory_order_relaxed);
    while (t_s > now) {
      if (now_s_.compare_exchange_weak(now, t_s, std::memory_order_release)) {
        advanced_at_ns_.store(std::chrono::steady_clock::now().time_since_epoch().count(),
                              std::memory_order_release);
        // Only the first advance replaces -inf: it alone sets the start and publishes it.
        if (now == -std::numeric_limits<double>::infinity()) {
          start_s_.store(t_s, std::memory_order_relaxed);
          started_.store(true, std::memory_order_release);
        }
        wake_all();
        return;
      }
    }
  }
  // The current time (s); 0 until started().
  double now_s() const noexcept { return started() ? now_s_.load(std::memory_order_acquire) : 0.0; }
  bool started() const noexcept { return started_.load(std::memory_order_acquire); }
  // The time (s) of the first advance: periodic activations and the run's deadline count from
  // it, whenever a thread first looks. 0 until started().
  double start_s() const noexcept {
    return started() ? start_s_.load(std::memory_order_relaxed) : 0.0;
  }
  // Steady-clock time of the last advance (the tick's arrival).
  std::chrono::steady_clock::time_point advanced_at() const noexcept {
    return std::chrono::steady_clock::time_point(
        std::chrono::steady_clock::duration(advanced_at_ns_.load(std::memory_order_acquire)));
  }

  // Blocks until the clock has started and now_s() >= t_s, or `cancel` becomes true (the caller
  // then calls wake_all() to make waiters look). Returns whether the time was reached.
  bool wait_until(double t_s, const std::atomic<bool>& cancel) const noexcept {
    while (true) {
      const std::uint32_t seen = generation_.load(std::memory_order_acquire);
      if (cancel.load(std::memory_order_acquire)) return false;
      if (started() && now_s() >= t_s) return true;
      generation_.wait(seen, std::memory_order_acquire);
    }
  }
  // Makes every wait_until() check its condition again.
  void wake_all() const noexcept {
    generation_.fetch_add(1, std::memory_order_acq_rel);
    generation_.notify_all();
  }

 private:
  std::atomic<double> now_s_{-std::numeric_limits<double>::infinity()};
  std::atomic<double> start_s_{0.0};  // published by started_'s release store
  std::atomic<bool> started_{false};
  std::atomic<std::chrono::steady_clock::rep> advanced_at_ns_{0};
  mutable std::atomic<std::uint32_t> generation_{0};
};

}  // namespace vantage::runtime
