#include "vantage/runtime/stepped_executor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "vantage/runtime/stop_signal.hpp"

namespace vantage::runtime {
namespace {

using ::testing::HasSubstr;

// Emits the time of each of its steps.
struct Ticker final : Component {
  bool step(Context& ctx) override {
    (void)out.try_push(ctx.now_s());
    return true;
  }
  OutputPort<double>& out = add_output<double>("out");
};

// Records (its step time, the value received) for every item.
struct Recorder final : Component {
  bool step(Context& ctx) override {
    double v = 0.0;
    if (!in.try_pop(v)) return false;
    seen.emplace_back(ctx.now_s(), v);
    return true;
  }
  void shutdown() override { ++shutdowns; }
  std::vector<std::pair<double, double>> seen;
  int shutdowns = 0;
  InputPort<double>& in = add_input<double>("in");
};

TEST(SteppedExecutor, OutputsBecomeVisibleAtStepEnd) {
  GraphBuilder b;
  b.add<Ticker>("camera", ScheduleConfig{.period_s = 1.0, .modeled_duration_s = 0.25});
  Recorder& rec = b.add<Recorder>("mapping", ScheduleConfig{.modeled_duration_s = 0.5});
  b.connect("camera.out", "mapping.in");
  SteppedExecutor ex(b.build(), {.max_virtual_time_s = 3.5});
  std::vector<StepRecord> trace;
  ex.set_step_observer([&](const StepRecord& r) { trace.push_back(r); });
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kDeadline);
  EXPECT_DOUBLE_EQ(r.elapsed_s, 3.5);
  // Frames produced at 0, 1, 2, 3 arrive at 0.25, 1.25, 2.25, 3.25.
  ASSERT_EQ(rec.seen.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(rec.seen[i].second, static_cast<double>(i));
    EXPECT_DOUBLE_EQ(rec.seen[i].first, static_cast<double>(i) + 0.25);
  }
  // The first steps: camera at 0 (ends 0.25); mapping at 0 finds nothing (its initial step,
  // which takes no time), wakes when the frame lands at 0.25 and works until 0.75, then finds
  // nothing again at 0.75.
  ASSERT_GE(trace.size(), 4u);
  EXPECT_EQ(trace[0], (StepRecord{0, 0, 0.0, 0.25, true}));
  EXPECT_EQ(trace[1], (StepRecord{1, 1, 0.0, 0.0, false}));
  EXPECT_EQ(trace[2], (StepRecord{2, 1, 0.25, 0.75, true}));
  EXPECT_EQ(trace[3], (StepRecord{3, 1, 0.75, 0.75, false}));
  EXPECT_EQ(rec.shutdowns, 1);
}

TEST(SteppedExecutor, PeriodicOverrunSkipsToNextActivation) {
  struct Slow final : Component {
    bool step(Context& ctx) override {
      starts.push_back(ctx.now_s());
      return true;
    }
    std::vector<double> starts;
  };
  GraphBuilder b;
  Slow& slow = b.add<Slow>("slow", ScheduleConfig{.period_s = 1.0, .modeled_duration_s = 2.5});
  SteppedExecutor ex(b.build(), {.max_virtual_time_s = 9.5});
  const RunResult r = ex.run();
  EXPECT_EQ(slow.starts, (std::vector<double>{0.0, 3.0, 6.0, 9.0}));
  EXPECT_EQ(r.stats[0].overruns, 3u);
  EXPECT_DOUBLE_EQ(r.stats[0].mean_step_s, 2.5);
}

TEST(SteppedExecutor, ReportedDurationOverridesModel) {
  struct Reporter final : Component {
    bool step(Context& ctx) override {
      EXPECT_TRUE(ctx.is_virtual_time());
      EXPECT_DOUBLE_EQ(ctx.modeled_duration_s(), 1.0);
      starts.push_back(ctx.now_s());
      ctx.report_duration_s(0.125 * static_cast<double>(ctx.step_index() + 1));
      return true;
    }
    std::vector<double> starts;
  };
  GraphBuilder b;
  Reporter& rep = b.add<Reporter>("planner", ScheduleConfig{.modeled_duration_s = 1.0});
  SteppedExecutor ex(b.build(), {.max_steps = 4});
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kDeadline);
  EXPECT_EQ(rep.starts, (std::vector<double>{0.0, 0.125, 0.375, 0.75}));
}

TEST(SteppedExecutor, StagedRejectPushAnswersLikeAnImmediatePush) {
  struct Burst final : Component {
    bool step(Context& ctx) override {
      if (ctx.step_index() > 0) return false;
      for (int i = 0; i < 5; ++i) accepted.push_back(out.try_push(i));
      return true;
    }
    std::vector<bool> accepted;
    OutputPort<int>& out = add_output<int>("out");
  };
  struct Take final : Component {
    bool step(Context&) override {
      int v = 0;
      while (in.try_pop(v)) got.push_back(v);
      return false;
    }
    std::vector<int> got;
    InputPort<int>& in = add_input<int>("in");
  };
  GraphBuilder b;
  Burst& burst = b.add<Burst>("burst", ScheduleConfig{.modeled_duration_s = 1.0});
  Take& take = b.add<Take>("take", ScheduleConfig{.modeled_duration_s = 0.1});
  b.connect("burst.out", "take.in", {.capacity = 2});
  SteppedExecutor ex(b.build());
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kQuiescent);
  EXPECT_EQ(burst.accepted, (std::vector<bool>{true, true, false, false, false}));
  EXPECT_EQ(take.got, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.stats[1].queue_drops, 3u);
}

// A closed loop with random (seeded) values and durations: two runs must match bit for bit.
struct Noisy final : Component {
  explicit Noisy(unsigned seed) : rng(seed) {}
  bool step(Context& ctx) override {
    double v = 0.0;
    const bool got = in.try_pop(v);
    std::uniform_real_distribution<double> d(0.01, 0.2);
    ctx.report_duration_s(d(rng));
    const double next = v * 0.5 + d(rng);
    values.push_back(next);
    (void)out.try_push(next);
    return got;
  }
  std::mt19937_64 rng;
  std::vector<double> values;
  InputPort<double>& in = add_input<double>("in", kOptional);
  OutputPort<double>& out = add_output<double>("out");
};

std::pair<std::vector<StepRecord>, std::vector<double>> run_loop() {
  GraphBuilder b;
  b.add<Ticker>("camera", ScheduleConfig{.period_s = 0.1, .modeled_duration_s = 0.02});
  b.add<Noisy>("mapping", ScheduleConfig{}, 1u);
  b.add<Noisy>("planner", ScheduleConfig{}, 2u);
  Noisy& exec = b.add<Noisy>("execution", ScheduleConfig{.period_s = 0.05}, 3u);
  b.connect("camera.out", "mapping.in", {.capacity = 2, .policy = OverflowPolicy::kDropOldest});
  b.connect("mapping.out", "planner.in", {.capacity = 2});
  b.connect("planner.out", "execution.in", {.capacity = 2});
  SteppedExecutor ex(b.build(), {.max_virtual_time_s = 20.0});
  std::vector<StepRecord> trace;
  ex.set_step_observer([&](const StepRecord& r) { trace.push_back(r); });
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kDeadline);
  return {trace, exec.values};
}

TEST(SteppedExecutor, DeterministicTwoRunsIdenticalTraces) {
  const auto [trace_a, values_a] = run_loop();
  const auto [trace_b, values_b] = run_loop();
  ASSERT_GT(trace_a.size(), 500u);
  EXPECT_EQ(trace_a, trace_b);  // operator== compares doubles exactly
  ASSERT_EQ(values_a.size(), values_b.size());
  for (std::size_t i = 0; i < values_a.size(); ++i) {
    ASSERT_EQ(std::memcmp(&values_a[i], &values_b[i], sizeof(double)), 0) << i;
  }
}

TEST(SteppedExecutor, FaultStopsRunAndShutsEveryoneDown) {
  struct Boom final : Component {
    bool step(Context& ctx) override {
      if (ctx.now_s() >= 2.0) throw std::runtime_error("planner diverged");
      return true;
    }
  };
  GraphBuilder b;
  b.add<Ticker>("camera", ScheduleConfig{.period_s = 1.0, .modeled_duration_s = 0.1});
  Recorder& rec = b.add<Recorder>("mapping", ScheduleConfig{.modeled_duration_s = 0.1});
  b.add<Boom>("planner", ScheduleConfig{.period_s = 0.5, .modeled_duration_s = 0.1});
  b.connect("camera.out", "mapping.in");
  SteppedExecutor ex(b.build(), {.max_virtual_time_s = 100.0});
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kFailed);
  EXPECT_EQ(r.failed_component, "planner");
  EXPECT_THAT(r.error, HasSubstr("planner diverged"));
  EXPECT_DOUBLE_EQ(r.elapsed_s, 2.0);
  EXPECT_EQ(rec.shutdowns, 1);
  EXPECT_THROW(ex.run(), std::logic_error);
}

TEST(SteppedExecutor, StopPredicateSeesVirtualTime) {
  GraphBuilder b;
  b.add<Ticker>("camera", ScheduleConfig{.period_s = 0.25, .modeled_duration_s = 0.0});
  SteppedExecutor ex(b.build());
  const RunResult r = ex.run([](double now_s) { return now_s >= 1.0; });
  EXPECT_EQ(r.status, RunStatus::kStopped);
  EXPECT_DOUBLE_EQ(r.elapsed_s, 1.0);
  EXPECT_EQ(r.stats[0].steps, 5u);  // 0, 0.25, 0.5, 0.75, 1.0
}

TEST(SteppedExecutor, QuiescentWhenNothingCanRun) {
  GraphBuilder b;
  Recorder& rec = b.add<Recorder>("mapping", ScheduleConfig{.modeled_duration_s = 0.1});
  (void)rec;
  struct Src final : Component {
    bool step(Context&) override { return false; }
    OutputPort<double>& out = add_output<double>("out");
  };
  b.add<Src>("src", ScheduleConfig{.modeled_duration_s = 0.1});
  b.connect("src.out", "mapping.in");
  SteppedExecutor ex(b.build());
  EXPECT_EQ(ex.run().status, RunStatus::kQuiescent);
}

TEST(SteppedExecutor, SignalInterruptsCleanly) {
  struct Raiser final : Component {
    bool step(Context& ctx) override {
      if (ctx.step_index() == 10) std::raise(SIGINT);
      return true;
    }
  };
  clear_stop_signal();
  install_stop_signal_handlers();
  GraphBuilder b;
  b.add<Raiser>("raiser", ScheduleConfig{.period_s = 1.0, .modeled_duration_s = 0.5});
  Recorder& rec = b.add<Recorder>("mapping", ScheduleConfig{.modeled_duration_s = 0.1});
  struct Src final : Component {
    bool step(Context&) override { return false; }
    OutputPort<double>& out = add_output<double>("out");
  };
  b.add<Src>("src", ScheduleConfig{.modeled_duration_s = 0.1});
  b.connect("src.out", "mapping.in");
  SteppedExecutor ex(b.build());
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kInterrupted);
  EXPECT_EQ(r.signal, SIGINT);
  EXPECT_EQ(rec.shutdowns, 1);
  EXPECT_EQ(r.stats[0].steps, 11u);
  clear_stop_signal();
  uninstall_stop_signal_handlers();
}

TEST(SteppedExecutor, ComponentCanRequestStop) {
  struct Done final : Component {
    bool step(Context& ctx) override {
      if (ctx.now_s() >= 3.0) ctx.request_stop();
      return true;
    }
  };
  GraphBuilder b;
  b.add<Done>("mission", ScheduleConfig{.period_s = 1.0, .modeled_duration_s = 0.1});
  SteppedExecutor ex(b.build());
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kStopped);
  EXPECT_DOUBLE_EQ(r.elapsed_s, 3.0);
}

}  // namespace
}  // namespace vantage::runtime
