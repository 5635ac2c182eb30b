#include "vantage/runtime/stepped_executor.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "vantage/runtime/stop_signal.hpp"

namespace vantage::runtime {
namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

std::int64_t to_ns(double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds * 1e9));
}

}  // namespace

struct SteppedExecutor::Slot {
  Slot(Component& c, const ScheduleConfig& s, std::size_t samples)
      : component(c), schedule(s), durations(samples) {}
  Component& component;
  ScheduleConfig schedule;
  Context context;
  DurationStats durations;
  std::int64_t period_ns = 0;    // > 0: periodic
  std::uint64_t activation = 0;  // periodic: index of the next activation
  bool busy = false;
  std::int64_t busy_until_ns = 0;
  bool waiting = false;         // data-driven: idle until an input receives data
  std::int64_t ready_ns = 0;    // data-driven, not waiting: when it may start
  std::uint32_t seen_wake = 0;  // wake counter at the start of the last step
  bool last_did_work = false;
  std::uint64_t steps = 0;
  std::uint64_t busy_steps = 0;
  std::uint64_t overruns = 0;

  // When this component would start next (kNever if waiting / busy).
  std::int64_t start_time() const {
    if (busy) return kNever;
    if (period_ns > 0) return static_cast<std::int64_t>(activation) * period_ns;
    return waiting ? kNever : ready_ns;
  }
};

SteppedExecutor::SteppedExecutor(Graph graph, SteppedExecutorConfig config)
    : graph_(std::move(graph)), config_(config) {
  if (!std::isfinite(config_.max_virtual_time_s) || config_.max_virtual_time_s < 0.0) {
    throw std::invalid_argument("SteppedExecutor: max_virtual_time_s must be finite and >= 0");
  }
}

RunResult SteppedExecutor::run(const StopPredicate& stop_when) {
  if (ran_) throw std::logic_error("SteppedExecutor::run() may be called only once");
  ran_ = true;

  std::vector<Slot> slots;
  slots.reserve(graph_.size());
  for (std::size_t i = 0; i < graph_.size(); ++i) {
    Slot& s = slots.emplace_back(graph_.component(i), graph_.schedule(i), config_.duration_samples);
    s.period_ns =
        s.schedule.period_s > 0.0 ? std::max<std::int64_t>(1, to_ns(s.schedule.period_s)) : 0;
    s.context.name_ = &s.component.name();
    s.context.virtual_time_ = true;
    s.context.modeled_duration_s_ = s.schedule.modeled_duration_s;
    for (const auto& output : s.component.outputs()) output->set_staged(true);
  }
  const std::int64_t deadline_ns =
      config_.max_virtual_time_s > 0.0 ? to_ns(config_.max_virtual_time_s) : kNever;

  RunResult result;
  bool done = false;
  std::uint64_t sequence = 0;
  now_ns_ = 0;

  auto finish = [&](RunStatus status) {
    result.status = status;
    done = true;
  };

  while (!done) {
    if (const int sig = stop_signal_received(); sig != 0) {
      result.signal = sig;
      finish(RunStatus::kInterrupted);
      break;
    }
    // Waiting components that were woken (e.g. a consumer made room in a full queue) are ready.
    for (Slot& s : slots) {
      if (s.waiting && s.component.wake_signal().value() != s.seen_wake) {
        s.waiting = false;
        s.ready_ns = now_ns_;
      }
    }
    std::int64_t t = kNever;
    for (const Slot& s : slots) {
      t = std::min(t, s.busy ? s.busy_until_ns : s.start_time());
    }
    if (t == kNever) {
      finish(RunStatus::kQuiescent);
      break;
    }
    if (t > deadline_ns) {
      now_ns_ = deadline_ns;
      finish(RunStatus::kDeadline);
      break;
    }
    now_ns_ = t;

    // 1. Steps ending now: their outputs become visible.
    for (Slot& s : slots) {
      if (!s.busy || s.busy_until_ns != t) continue;
      s.busy = false;
      for (const auto& output : s.component.outputs()) output->flush_staged();
      if (s.period_ns > 0) {
        const std::int64_t next = static_cast<std::int64_t>(s.activation) * s.period_ns;
        if (t > next) {
          ++s.overruns;
          s.activation = static_cast<std::uint64_t>((t + s.period_ns - 1) / s.period_ns);
        }
      } else if (s.last_did_work || s.component.wake_signal().value() != s.seen_wake) {
        s.ready_ns = t;
        s.waiting = false;
      } else {
        s.waiting = true;
      }
    }
    // 2. Waiting data-driven components whose inputs received data are ready now.
    for (Slot& s : slots) {
      if (s.waiting && s.component.wake_signal().value() != s.seen_wake) {
        s.waiting = false;
        s.ready_ns = t;
      }
    }
    // 3. Steps starting now, in graph order.
    bool stop_requested = false;
    for (std::size_t i = 0; i < slots.size() && !done; ++i) {
      Slot& s = slots[i];
      if (s.start_time() != t) continue;
      Context& ctx = s.context;
      ctx.now_s_ = now_s();
      ctx.reported_duration_s_ = -1.0;
      ctx.step_index_ = s.steps;
      ctx.wall_start_ = std::chrono::steady_clock::now();
      s.seen_wake = s.component.wake_signal().value();
      bool did_work = false;
      try {
        did_work = s.component.step(ctx);
      } catch (const std::exception& e) {
        result.failed_component = s.component.name();
        result.error = "component '" + s.component.name() + "' failed in step(): " + e.what();
        finish(RunStatus::kFailed);
        break;
      } catch (...) {
        result.failed_component = s.component.name();
        result.error = "component '" + s.component.name() + "' failed in step(): unknown exception";
        finish(RunStatus::kFailed);
        break;
      }
      double duration_s = ctx.reported_duration_s_;
      if (duration_s < 0.0 && !did_work) duration_s = 0.0;  // looking for work is free
      if (duration_s < 0.0) duration_s = s.schedule.modeled_duration_s;
      if (duration_s < 0.0) duration_s = ctx.wall_elapsed_s();
      const std::int64_t duration_ns = to_ns(duration_s);
      s.busy = true;
      s.busy_until_ns = t + duration_ns;
      s.last_did_work = did_work;
      if (s.period_ns > 0) ++s.activation;
      ++s.steps;
      if (did_work) ++s.busy_steps;
      s.durations.add(static_cast<double>(duration_ns) * 1e-9);
      if (observer_) {
        observer_(StepRecord{sequence, i, now_s(), static_cast<double>(s.busy_until_ns) * 1e-9,
                             did_work});
      }
      ++sequence;
      if (ctx.stop_requested_) stop_requested = true;
      if (config_.max_steps > 0 && sequence >= config_.max_steps) {
        finish(RunStatus::kDeadline);
      }
    }
    if (done) break;
    if (stop_requested) {
      finish(RunStatus::kStopped);
      break;
    }
    if (stop_when) {
      bool should_stop = false;
      try {
        should_stop = stop_when(now_s());
      } catch (const std::exception& e) {
        result.failed_component = "<stop predicate>";
        result.error = std::string("the stop predicate failed: ") + e.what();
        finish(RunStatus::kFailed);
        break;
      }
      if (should_stop) finish(RunStatus::kStopped);
    }
  }

  for (Slot& s : slots) {
    try {
      s.component.shutdown();
    } catch (const std::exception& e) {
      if (result.status != RunStatus::kFailed) {
        result.status = RunStatus::kFailed;
        result.failed_component = s.component.name();
        result.error = "component '" + s.component.name() + "' failed in shutdown(): " + e.what();
      }
    } catch (...) {
      if (result.status != RunStatus::kFailed) {
        result.status = RunStatus::kFailed;
        result.failed_component = s.component.name();
        result.error =
            "component '" + s.component.name() + "' failed in shutdown(): unknown exception";
      }
    }
  }
  result.elapsed_s = now_s();
  for (Slot& s : slots) {
    ComponentStats st;
    st.name = s.component.name();
    st.steps = s.steps;
    st.busy_steps = s.busy_steps;
    st.mean_step_s = s.durations.mean_s();
    st.p99_step_s = s.durations.percentile_s(0.99);
    st.max_step_s = s.durations.max_s();
    st.overruns = s.overruns;
    st.queue_drops = s.component.input_drops();
    result.stats.push_back(std::move(st));
  }
  return result;
}

}  // namespace vantage::runtime
