#include "vantage/runtime/threaded_executor.hpp"

#include <pthread.h>
#include <sched.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>

#include "vantage/runtime/cpu_affinity.hpp"
#include "vantage/runtime/stop_signal.hpp"

namespace vantage::runtime {

using Clock = std::chrono::steady_clock;

// An external clock's ticks are sums of periods (rounded to its message's ns): an activation
// counts as reached this close before it.
constexpr double kClockTolerance_s = 1e-6;

std::string format_seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g s", s);
  return text;
}

struct ThreadedExecutor::Worker {
  Worker(Component& c, const ScheduleConfig& s, std::size_t samples)
      : component(c), schedule(s), durations(samples), wakeups(samples) {}
  Component& component;
  ScheduleConfig schedule;
  Context context;
  DurationStats durations;  // written by the worker thread, read after join
  DurationStats wakeups;    // periodic: step begin - activation
  std::uint64_t steps = 0;
  std::uint64_t busy_steps = 0;
  std::uint64_t overruns = 0;
  std::uint64_t deadline_misses = 0;
  std::uint32_t consecutive_overruns = 0;
  // Steady-clock time (ns since its epoch) at which the running step began; -1 between steps.
  // Written by the worker, read by the supervisor's stall check.
  std::atomic<std::int64_t> step_began_ns{-1};
  std::thread thread;

  // A periodic sleep on the worker's own mutex and condition variable: waking on time never
  // waits for another thread's lock (the supervisor's poll, other periodic components).
  bool sleep_until(Clock::time_point deadline, const std::atomic<bool>& stopping) {
    std::unique_lock<std::mutex> lock(sleep_mutex);
    return sleep_cv.wait_until(lock, deadline,
                               [&] { return stopping.load(std::memory_order_acquire); });
  }
  void wake() {
    { std::lock_guard<std::mutex> lock(sleep_mutex); }  // a sleeper is either waiting or sees stop
    sleep_cv.notify_all();
  }
  std::mutex sleep_mutex;
  std::condition_variable sleep_cv;
};

ThreadedExecutor::ThreadedExecutor(Graph graph, ThreadedExecutorConfig config)
    : graph_(std::move(graph)), config_(config) {
  if (!std::isfinite(config_.max_duration_s) || config_.max_duration_s < 0.0) {
    throw std::invalid_argument("ThreadedExecutor: max_duration_s must be finite and >= 0");
  }
  if (!std::isfinite(config_.poll_period_s) || config_.poll_period_s <= 0.0) {
    throw std::invalid_argument("ThreadedExecutor: poll_period_s must be finite and > 0");
  }
  for (std::size_t i = 0; i < graph_.size(); ++i) {
    workers_.push_back(std::make_unique<Worker>(graph_.component(i), graph_.schedule(i),
                                                config_.duration_samples));
  }
}

ThreadedExecutor::~ThreadedExecutor() {
  for (auto& w : workers_) {
    if (w->thread.joinable()) w->thread.join();  // only if run() itself threw
  }
}

void ThreadedExecutor::request_stop() noexcept {
  stop_requested_before_run_.store(true, std::memory_order_relaxed);
  stop(RunStatus::kStopped);
}

void ThreadedExecutor::stop(RunStatus status, int signal) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!status_set_ || (status == RunStatus::kFailed && status_ != RunStatus::kFailed)) {
      status_ = status;
      status_set_ = true;
      if (status == RunStatus::kInterrupted) signal_ = signal;
    }
    stopping_.store(true, std::memory_order_release);
  }
  wake_cv_.notify_all();
  if (config_.clock) config_.clock->wake_all();
  for (auto& w : workers_) {
    w->wake();
    w->component.wake_signal().notify();
  }
}

double ThreadedExecutor::now_s(Clock::time_point now) const {
  if (config_.clock) return config_.clock->now_s();
  return std::chrono::duration<double>(now - start_).count();
}

void ThreadedExecutor::fail(const std::string& component, const std::string& what,
                            const char* where) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (failed_component_.empty()) {
      failed_component_ = component;
      error_ = "component '" + component + "' failed in " + where + ": " + what;
    }
  }
  stop(RunStatus::kFailed);
}

bool ThreadedExecutor::wait_until_or_stopped(Clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  return wake_cv_.wait_until(lock, deadline,
                             [&] { return stopping_.load(std::memory_order_acquire); });
}

void ThreadedExecutor::worker_main(Worker& w) {
  Context& ctx = w.context;
  ctx.name_ = &w.component.name();
  ctx.virtual_time_ = false;
  ctx.modeled_duration_s_ = w.schedule.modeled_duration_s;
  const bool periodic = w.schedule.period_s > 0.0;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(w.schedule.period_s));
  std::uint64_t activation = 0;  // index k of the next periodic activation
  WakeSignal& wake = w.component.wake_signal();
  const ExternalClock* clock = config_.clock.get();
  double clock_start_s = 0.0;  // the external clock's first time (activation 0)

  while (!stopping_.load(std::memory_order_acquire)) {
    if (periodic && clock != nullptr) {
      if (activation == 0) {
        if (!clock->wait_until(-std::numeric_limits<double>::infinity(), stopping_)) break;
        clock_start_s = clock->start_s();
      } else if (!clock->wait_until(
                     clock_start_s + w.schedule.period_s * activation - kClockTolerance_s,
                     stopping_)) {
        break;
      }
    } else if (periodic) {
      if (w.sleep_until(start_ + period * activation, stopping_)) break;
    }
    const std::uint32_t seen = wake.value();
    const Clock::time_point begin = Clock::now();
    if (periodic) {
      const Clock::time_point due =
          clock != nullptr
              ? clock->advanced_at()
              : start_ + std::chrono::duration_cast<Clock::duration>(period * activation);
      w.wakeups.add(std::max(0.0, std::chrono::duration<double>(begin - due).count()));
    }
    ctx.now_s_ = now_s(begin);
    ctx.wall_start_ = begin;
    ctx.reported_duration_s_ = -1.0;
    ctx.step_index_ = w.steps;
    bool did_work = false;
    w.step_began_ns.store(begin.time_since_epoch().count(), std::memory_order_relaxed);
    try {
      did_work = w.component.step(ctx);
    } catch (const std::exception& e) {
      w.step_began_ns.store(-1, std::memory_order_relaxed);
      fail(w.component.name(), e.what(), "step()");
      break;
    } catch (...) {
      w.step_began_ns.store(-1, std::memory_order_relaxed);
      fail(w.component.name(), "unknown exception", "step()");
      break;
    }
    w.step_began_ns.store(-1, std::memory_order_relaxed);
    const Clock::time_point end = Clock::now();
    ++w.steps;
    if (did_work) ++w.busy_steps;
    const double step_s = std::chrono::duration<double>(end - begin).count();
    w.durations.add(step_s);
    if (w.schedule.deadline_s > 0.0 && step_s > w.schedule.deadline_s) ++w.deadline_misses;
    if (ctx.stop_requested_) {
      stop(RunStatus::kStopped);
      break;
    }
    if (periodic) {
      ++activation;
      bool overran = false;
      if (clock != nullptr) {
        const double since_start_s = clock->now_s() - clock_start_s;
        if (since_start_s > w.schedule.period_s * activation + kClockTolerance_s) {
          overran = true;
          activation = static_cast<std::uint64_t>(since_start_s / w.schedule.period_s) + 1;
        }
      } else if (end > start_ + period * activation) {
        overran = true;
        // Skip to the first activation after the step ended.
        activation = static_cast<std::uint64_t>((end - start_) / period) + 1;
      }
      if (overran) {
        ++w.overruns;
        ++w.consecutive_overruns;
        const std::uint32_t limit = w.schedule.max_consecutive_overruns;
        if (limit > 0 && w.consecutive_overruns >= limit) {
          fail(w.component.name(),
               "overran its period of " + format_seconds(w.schedule.period_s) + " " +
                   std::to_string(limit) + " times in a row (max_consecutive_overruns)",
               "step()");
          break;
        }
      } else {
        w.consecutive_overruns = 0;
      }
    } else if (!did_work) {
      while (wake.value() == seen && !stopping_.load(std::memory_order_acquire)) wake.wait(seen);
    }
  }
}

bool ThreadedExecutor::check_stalls(Clock::time_point now) {
  for (auto& w : workers_) {
    if (w->schedule.stall_timeout_s <= 0.0) continue;
    const std::int64_t began = w->step_began_ns.load(std::memory_order_relaxed);
    if (began < 0) continue;
    const double running_s =
        std::chrono::duration<double>(now.time_since_epoch() - Clock::duration(began)).count();
    if (running_s > w->schedule.stall_timeout_s) {
      fail(w->component.name(),
           "stalled: its step has run for " + format_seconds(running_s) + " (stall_timeout_s " +
               format_seconds(w->schedule.stall_timeout_s) + ")",
           "step()");
      return true;
    }
  }
  return false;
}

void ThreadedExecutor::apply_thread_settings() {
  std::string refused;
  for (auto& w : workers_) {
    const pthread_t handle = w->thread.native_handle();
    if (w->schedule.cpu >= 0) {
      const std::string reason = pin_thread_to_cpu(handle, w->schedule.cpu);
      if (!reason.empty()) {
        refused += (refused.empty() ? "" : "; ") + w->component.name() + ": cpu " +
                   std::to_string(w->schedule.cpu) + " (" + reason + ")";
      }
    }
    if (w->schedule.fifo_priority > 0) {
      sched_param param{};
      param.sched_priority = w->schedule.fifo_priority;
      const int rc = pthread_setschedparam(handle, SCHED_FIFO, &param);
      if (rc != 0) {
        refused += (refused.empty() ? "" : "; ") + w->component.name() + ": SCHED_FIFO " +
                   std::to_string(w->schedule.fifo_priority) + " (" + std::strerror(rc) + ")";
      }
    }
  }
  if (!refused.empty()) {
    std::fprintf(stderr,
                 "vantage runtime: warning: the OS refused thread settings, continuing with "
                 "defaults: %s\n",
                 refused.c_str());
  }
}

RunResult ThreadedExecutor::run(const StopPredicate& stop_when) {
  if (ran_) throw std::logic_error("ThreadedExecutor::run() may be called only once");
  ran_ = true;
  start_ = Clock::now();
  double elapsed_clock_s = 0.0;
  if (!stop_requested_before_run_.load(std::memory_order_relaxed)) {
    for (auto& w : workers_)
      w->thread = std::thread([this, worker = w.get()] { worker_main(*worker); });
    if (config_.apply_realtime) apply_thread_settings();

    const auto poll = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(config_.poll_period_s));
    const auto deadline = start_ + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(config_.max_duration_s));
    const ExternalClock* clock = config_.clock.get();
    double clock_start_s = 0.0;
    bool clock_started = false;
    while (!stopping_.load(std::memory_order_acquire)) {
      const Clock::time_point now = Clock::now();
      double elapsed_s = std::chrono::duration<double>(now - start_).count();
      bool past_deadline = config_.max_duration_s > 0.0 && now >= deadline;
      if (clock != nullptr) {
        if (!clock_started && clock->started()) {
          clock_started = true;
          clock_start_s = clock->start_s();
        }
        elapsed_s = clock_started ? clock->now_s() - clock_start_s : 0.0;
        past_deadline = config_.max_duration_s > 0.0 && elapsed_s >= config_.max_duration_s;
      }
      if (const int sig = stop_signal_received(); sig != 0) {
        stop(RunStatus::kInterrupted, sig);
        break;
      }
      if (past_deadline) {
        stop(RunStatus::kDeadline);
        break;
      }
      if (check_stalls(now)) break;
      if (stop_when) {
        bool should_stop = false;
        try {
          should_stop = stop_when(elapsed_s);
        } catch (const std::exception& e) {
          fail("<stop predicate>", e.what(), "the stop predicate");
          break;
        }
        if (should_stop) {
          stop(RunStatus::kStopped);
          break;
        }
      }
      Clock::time_point next = now + poll;
      if (clock == nullptr && config_.max_duration_s > 0.0 && deadline < next) next = deadline;
      wait_until_or_stopped(next);
    }
    if (clock != nullptr) elapsed_clock_s = clock_started ? clock->now_s() - clock_start_s : 0.0;
    for (auto& w : workers_) w->thread.join();
  }
  const double elapsed_s = config_.clock
                               ? elapsed_clock_s
                               : std::chrono::duration<double>(Clock::now() - start_).count();

  for (auto& w : workers_) {
    try {
      w->component.shutdown();
    } catch (const std::exception& e) {
      fail(w->component.name(), e.what(), "shutdown()");
    } catch (...) {
      fail(w->component.name(), "unknown exception", "shutdown()");
    }
  }

  RunResult result;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    result.status = status_;
    result.signal = signal_;
    result.failed_component = failed_component_;
    result.error = error_;
  }
  result.elapsed_s = elapsed_s;
  for (auto& w : workers_) {
    ComponentStats s;
    s.name = w->component.name();
    s.steps = w->steps;
    s.busy_steps = w->busy_steps;
    s.mean_step_s = w->durations.mean_s();
    s.p99_step_s = w->durations.percentile_s(0.99);
    s.max_step_s = w->durations.max_s();
    s.overruns = w->overruns;
    s.deadline_misses = w->deadline_misses;
    s.p99_wakeup_latency_s = w->wakeups.percentile_s(0.99);
    s.max_wakeup_latency_s = w->wakeups.max_s();
    s.queue_drops = w->component.input_drops();
    result.stats.push_back(std::move(s));
  }
  return result;
}

}  // namespace vantage::runtime
