#include "vantage/runtime/threaded_executor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "vantage/runtime/stop_signal.hpp"

namespace vantage::runtime {
namespace {

using ::testing::HasSubstr;

#if defined(__SANITIZE_THREAD__)
constexpr int kPipelineItems = 20'000;
#else
constexpr int kPipelineItems = 200'000;
#endif

std::atomic<int> g_shutdowns{0};

// Emits 0 .. count-1, retrying refused pushes on its next step.
struct Counter final : Component {
  explicit Counter(int count) : count(count) {}
  bool step(Context&) override {
    if (next >= count) return false;
    if (!out.try_push(next)) return false;
    ++next;
    return true;
  }
  void shutdown() override { ++g_shutdowns; }
  int count;
  int next = 0;
  OutputPort<int>& out = add_output<int>("out");
};

struct Doubler final : Component {
  bool step(Context&) override {
    if (pending) {
      if (!out.try_push(held)) return false;
      pending = false;
      return true;
    }
    int v = 0;
    if (!in.try_pop(v)) return false;
    held = 2 * v;
    pending = !out.try_push(held);
    return true;
  }
  void shutdown() override { ++g_shutdowns; }
  bool pending = false;
  int held = 0;
  InputPort<int>& in = add_input<int>("in");
  OutputPort<int>& out = add_output<int>("out");
};

struct Summer final : Component {
  bool step(Context&) override {
    int v = 0;
    if (!in.try_pop(v)) return false;
    in_order &= (v == 2 * static_cast<int>(received.load(std::memory_order_relaxed)));
    sum += v;
    received.fetch_add(1, std::memory_order_release);
    return true;
  }
  void shutdown() override { ++g_shutdowns; }
  std::atomic<long long> received{0};
  long long sum = 0;
  bool in_order = true;
  InputPort<int>& in = add_input<int>("in");
};

// Throws from step() after `fail_after` steps.
struct Faulty final : Component {
  explicit Faulty(int fail_after) : fail_after(fail_after) {}
  bool step(Context&) override {
    if (++steps > fail_after) throw std::runtime_error("sensor unplugged");
    return true;
  }
  void shutdown() override { ++g_shutdowns; }
  int fail_after;
  int steps = 0;
};

// Data-driven with an optional, unconnected input: should be stepped once, then sleep.
struct Idle final : Component {
  bool step(Context&) override {
    ++steps;
    return false;
  }
  void shutdown() override { ++g_shutdowns; }
  std::atomic<int> steps{0};
  InputPort<int>& in = add_input<int>("in", kOptional);
};

struct Periodic final : Component {
  bool step(Context& ctx) override {
    if (steps == 0) first_s = ctx.now_s();
    last_s = ctx.now_s();
    ++steps;
    return true;
  }
  void shutdown() override { ++g_shutdowns; }
  int steps = 0;
  double first_s = 0.0;
  double last_s = 0.0;
};

struct Raiser final : Component {
  explicit Raiser(int signal_number) : signal_number(signal_number) {}
  bool step(Context&) override {
    if (++steps == 3) std::raise(signal_number);
    return true;
  }
  void shutdown() override { ++g_shutdowns; }
  int signal_number;
  int steps = 0;
};

TEST(ThreadedExecutor, PipelineDeliversEverythingInOrder) {
  g_shutdowns = 0;
  GraphBuilder b;
  b.add<Counter>("source", {}, kPipelineItems);
  b.add<Doubler>("doubler", {});
  Summer& sink = b.add<Summer>("sink", {});
  b.connect("source.out", "doubler.in", {.capacity = 64});
  b.connect("doubler.out", "sink.in", {.capacity = 64});
  ThreadedExecutor ex(b.build(), {.max_duration_s = 120.0});
  const RunResult r = ex.run(
      [&](double) { return sink.received.load(std::memory_order_acquire) == kPipelineItems; });
  EXPECT_EQ(r.status, RunStatus::kStopped) << r.error;
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(sink.received.load(), kPipelineItems);
  EXPECT_TRUE(sink.in_order);
  EXPECT_EQ(sink.sum, static_cast<long long>(kPipelineItems) * (kPipelineItems - 1));
  EXPECT_EQ(g_shutdowns.load(), 3);
  ASSERT_EQ(r.stats.size(), 3u);
  EXPECT_EQ(r.stats[2].name, "sink");
  EXPECT_EQ(r.stats[2].busy_steps, static_cast<std::uint64_t>(kPipelineItems));
  EXPECT_GE(r.stats[0].max_step_s, r.stats[0].p99_step_s);
  EXPECT_GE(r.stats[0].max_step_s, r.stats[0].mean_step_s);
  std::printf("%s", format_stats(r).c_str());
}

TEST(ThreadedExecutor, FaultStopsRunAndEveryShutdownRunsOnce) {
  g_shutdowns = 0;
  GraphBuilder b;
  b.add<Periodic>("clock", ScheduleConfig{.period_s = 0.001});
  b.add<Faulty>("camera", {}, 100);
  b.add<Idle>("idle", {});
  ThreadedExecutor ex(b.build(), {.max_duration_s = 60.0});
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kFailed);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(exit_code(r), 1);
  EXPECT_EQ(r.failed_component, "camera");
  EXPECT_THAT(r.error, HasSubstr("camera"));
  EXPECT_THAT(r.error, HasSubstr("sensor unplugged"));
  EXPECT_EQ(g_shutdowns.load(), 3);
  EXPECT_LT(r.elapsed_s, 30.0);
  EXPECT_THROW(ex.run(), std::logic_error);
}

TEST(ThreadedExecutor, ShutdownFailureIsReported) {
  struct BadShutdown final : Component {
    bool step(Context& ctx) override {
      ctx.request_stop();
      return true;
    }
    void shutdown() override { throw std::runtime_error("could not save"); }
  };
  GraphBuilder b;
  b.add<BadShutdown>("saver", {});
  ThreadedExecutor ex(b.build());
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kFailed);
  EXPECT_THAT(r.error, HasSubstr("saver"));
  EXPECT_THAT(r.error, HasSubstr("shutdown"));
  EXPECT_THAT(r.error, HasSubstr("could not save"));
}

TEST(ThreadedExecutor, IdleDataDrivenComponentSleeps) {
  g_shutdowns = 0;
  GraphBuilder b;
  Idle& idle = b.add<Idle>("idle", {});
  ThreadedExecutor ex(b.build(), {.max_duration_s = 0.2});
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kDeadline);
  // Stepped once at the start, then asleep in atomic::wait: no busy waiting.
  EXPECT_EQ(idle.steps.load(), 1);
  EXPECT_GE(r.elapsed_s, 0.2);
  EXPECT_EQ(g_shutdowns.load(), 1);
}

TEST(ThreadedExecutor, PeriodicActivationIsMeasured) {
  g_shutdowns = 0;
  GraphBuilder b;
  Periodic& p = b.add<Periodic>("tick", ScheduleConfig{.period_s = 0.005});
  ThreadedExecutor ex(b.build(), {.max_duration_s = 0.5});
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kDeadline);
  ASSERT_GE(p.steps, 2);
  const double measured_period_s = (p.last_s - p.first_s) / (p.steps - 1);
  std::printf("periodic 5 ms: %d steps in %.3f s, measured period %.3f ms, overruns %llu\n",
              p.steps, r.elapsed_s, measured_period_s * 1e3,
              static_cast<unsigned long long>(r.stats[0].overruns));
  RecordProperty("measured_period_ms", std::to_string(measured_period_s * 1e3));
  // Loose sanity bounds only (shared, noisy machines): ~100 activations expected.
  EXPECT_GE(p.steps, 10);
  EXPECT_LE(p.steps, 102);
  EXPECT_GE(measured_period_s, 0.004);
  // Each step's lateness after its activation: the wake-up latency.
  std::printf("wake-up latency p99 %.1f us, max %.1f us\n", 1e6 * r.stats[0].p99_wakeup_latency_s,
              1e6 * r.stats[0].max_wakeup_latency_s);
  EXPECT_GT(r.stats[0].max_wakeup_latency_s, 0.0);
  EXPECT_LE(r.stats[0].p99_wakeup_latency_s, r.stats[0].max_wakeup_latency_s);
  EXPECT_LT(r.stats[0].p99_wakeup_latency_s, 0.5);
}

TEST(ThreadedExecutor, RequestStopFromAnotherThread) {
  GraphBuilder b;
  b.add<Idle>("idle", {});
  ThreadedExecutor ex(b.build());
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ex.request_stop();
  });
  const RunResult r = ex.run();
  stopper.join();
  EXPECT_EQ(r.status, RunStatus::kStopped);
}

TEST(ThreadedExecutor, SigintTakesTheCleanPath) {
  for (int sig : {SIGINT, SIGTERM}) {
    g_shutdowns = 0;
    clear_stop_signal();
    install_stop_signal_handlers();
    GraphBuilder b;
    b.add<Raiser>("raiser", ScheduleConfig{.period_s = 0.001}, sig);
    b.add<Idle>("idle", {});
    ThreadedExecutor ex(b.build(), {.max_duration_s = 60.0});
    const RunResult r = ex.run();
    EXPECT_EQ(r.status, RunStatus::kInterrupted);
    EXPECT_EQ(r.signal, sig);
    EXPECT_EQ(exit_code(r), 128 + sig);
    EXPECT_EQ(g_shutdowns.load(), 2);
    EXPECT_LT(r.elapsed_s, 30.0);
    clear_stop_signal();
    uninstall_stop_signal_handlers();
  }
}

TEST(ThreadedExecutor, RefusedRealtimeSettingsFallBack) {
  GraphBuilder b;
  Periodic& p = b.add<Periodic>(
      "rt", ScheduleConfig{.period_s = 0.002, .fifo_priority = 10, .cpu = 100000 % 1024});
  ThreadedExecutor ex(b.build(), {.max_duration_s = 0.05});
  const RunResult r = ex.run();  // CPU 672 does not exist: the OS refuses; one warning
  EXPECT_EQ(r.status, RunStatus::kDeadline);
  EXPECT_GE(p.steps, 1);
}

TEST(ThreadedExecutor, QueueDropsAreReported) {
  struct Burst final : Component {
    bool step(Context& ctx) override {
      for (int i = 0; i < 10; ++i) (void)out.try_push(i);
      ctx.request_stop();
      return true;
    }
    OutputPort<int>& out = add_output<int>("out");
  };
  struct Never final : Component {
    bool step(Context&) override { return false; }
    InputPort<int>& in = add_input<int>("in");
  };
  GraphBuilder b;
  b.add<Burst>("burst", {});
  b.add<Never>("never", ScheduleConfig{.period_s = 10.0});
  b.connect("burst.out", "never.in", {.capacity = 4});
  ThreadedExecutor ex(b.build());
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kStopped);
  EXPECT_EQ(r.stats[1].queue_drops, 6u);
  EXPECT_LT(r.elapsed_s, 5.0) << "a long period must not delay the stop";
}

// Records the time of each step (s, the executor's clock).
struct TimeRecorder final : Component {
  bool step(Context& ctx) override {
    times.push_back(ctx.now_s());
    return true;
  }
  std::vector<double> times;
};

// A simulator's clock drives the run: a periodic component is stepped once per tick of its
// period, sees the clock's time, and the deadline counts clock seconds.
TEST(ThreadedExecutor, PeriodicComponentsFollowAnExternalClock) {
  auto clock = std::make_shared<ExternalClock>();
  GraphBuilder b;
  TimeRecorder& rec = b.add<TimeRecorder>("tick", ScheduleConfig{.period_s = 0.2});
  ThreadedExecutorConfig config;
  config.max_duration_s = 4.0;  // clock seconds
  config.clock = clock;
  ThreadedExecutor ex(b.build(), config);
  std::atomic<bool> done{false};
  std::thread sim([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // not started yet
    double t = 10.0;
    for (int i = 0; i < 400 && !done.load(); ++i) {
      // Ticks 0.1 clock seconds apart, every 10 ms of wall time: the 0.2 s component is
      // stepped on every other one.
      clock->advance_to(t);
      t += 0.1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  const RunResult r = ex.run();
  done = true;
  sim.join();
  EXPECT_EQ(r.status, RunStatus::kDeadline);
  // Clock seconds (the run takes about 0.4 s of wall time): the deadline is seen on a tick at or
  // past it, later by the ticks that pass while a loaded machine keeps the supervisor waiting.
  EXPECT_GE(r.elapsed_s, 4.0 - 1e-9);
  EXPECT_LT(r.elapsed_s, 5.0) << "clock seconds, not wall seconds";
  ASSERT_GE(rec.times.size(), 15u);
  // Activation 0 is the clock's first tick (10.0); a loaded machine may wake the thread a tick
  // or so late, but never before the clock starts and never past the next activation.
  EXPECT_GE(rec.times.front(), 10.0) << "the first step waits for the clock's start";
  EXPECT_LT(rec.times.front(), 10.2 - 1e-9) << "the first step is activation 0";
  // One step per activation (10.0 + 0.2 k), each at a tick at or after it: a thread woken late
  // may take the next activation a tick after its last step, never a second step for one.
  auto activation = [](double t) { return static_cast<int>(std::floor((t - 10.0) / 0.2 + 1e-6)); };
  for (std::size_t i = 1; i < rec.times.size(); ++i) {
    EXPECT_GT(activation(rec.times[i]), activation(rec.times[i - 1])) << "step " << i;
    EXPECT_GE(rec.times[i] - rec.times[i - 1], 0.1 - 1e-9) << "step " << i;
  }
  EXPECT_LE(rec.times.size(), static_cast<std::size_t>(r.elapsed_s / 0.2 + 1e-9) + 1);
}

// A clock that was already ticking when the run began (a simulator started first): activations
// and the deadline count from its first tick, not from the tick a thread first saw.
TEST(ThreadedExecutor, AClockStartedBeforeTheRunKeepsItsActivationGrid) {
  auto clock = std::make_shared<ExternalClock>();
  clock->advance_to(10.0);
  clock->advance_to(10.15);
  GraphBuilder b;
  TimeRecorder& rec = b.add<TimeRecorder>("tick", ScheduleConfig{.period_s = 0.2});
  ThreadedExecutorConfig config;
  config.max_duration_s = 1.0;  // clock seconds from 10.0
  config.clock = clock;
  ThreadedExecutor ex(b.build(), config);
  std::atomic<bool> done{false};
  std::thread sim([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    // 0.05 clock seconds every 10 ms of wall time: slow enough that a thread is rarely a tick late.
    for (int i = 1; i < 200 && !done.load(); ++i) {
      clock->advance_to(10.15 + 0.05 * i);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  const RunResult r = ex.run();
  done = true;
  sim.join();
  EXPECT_EQ(r.status, RunStatus::kDeadline);
  ASSERT_GE(rec.times.size(), 3u);
  EXPECT_GE(rec.times[0], 10.15 - 1e-9) << "activation 0 (10.0) is already past: it runs at once";
  EXPECT_GE(rec.times[1], 10.2 - 1e-9);
  EXPECT_LT(rec.times[1], 10.3 - 1e-9) << "activation 1 is 10.2, a period after the clock's start";
  // The deadline is 11.0 (from 10.15 it would be 11.15, with a step there).
  EXPECT_LT(rec.times.back(), 11.1) << "the deadline is a second after the clock's start";
}

TEST(ThreadedExecutor, AClockThatNeverStartsHoldsPeriodicComponentsUntilStop) {
  auto clock = std::make_shared<ExternalClock>();
  GraphBuilder b;
  Periodic& p = b.add<Periodic>("tick", ScheduleConfig{.period_s = 0.01});
  ThreadedExecutorConfig config;
  config.max_duration_s = 0.05;  // clock seconds: never reached either
  config.clock = clock;
  ThreadedExecutor ex(b.build(), config);
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ex.request_stop();
  });
  const RunResult r = ex.run();
  stopper.join();
  EXPECT_EQ(r.status, RunStatus::kStopped);
  EXPECT_EQ(p.steps, 0);
}

TEST(ThreadedExecutor, StepsLongerThanTheDeadlineAreCounted) {
  struct Sleeper final : Component {
    bool step(Context& ctx) override {
      // Every other step sleeps past the 5 ms deadline.
      if (ctx.step_index() % 2 == 1) std::this_thread::sleep_for(std::chrono::milliseconds(8));
      if (ctx.step_index() == 9) ctx.request_stop();
      return true;
    }
  };
  GraphBuilder b;
  b.add<Sleeper>("sleeper", ScheduleConfig{.period_s = 0.02, .deadline_s = 0.005});
  ThreadedExecutor ex(b.build());
  const RunResult r = ex.run();
  EXPECT_EQ(r.stats[0].steps, 10u);
  EXPECT_GE(r.stats[0].deadline_misses, 5u);
  EXPECT_LE(r.stats[0].deadline_misses, 7u) << "a 8 ms sleep misses, a no-op rarely";
}

// Fault limits: a step that runs past stall_timeout_s fails the run, naming the component, while
// the others are stopped and shut down as usual; the run returns once the stalled step does.
TEST(ThreadedExecutor, AStepPastItsStallTimeoutFailsTheRunNamingTheComponent) {
  struct Staller final : Component {
    bool step(Context& ctx) override {
      if (ctx.step_index() == 3) std::this_thread::sleep_for(std::chrono::milliseconds(400));
      return true;
    }
  };
  struct Ticker final : Component {
    bool step(Context&) override { return true; }
    void shutdown() override { ++shutdowns; }
    int shutdowns = 0;
  };
  GraphBuilder b;
  b.add<Staller>("planner", ScheduleConfig{.period_s = 0.01, .stall_timeout_s = 0.1});
  Ticker& other = b.add<Ticker>("other", ScheduleConfig{.period_s = 0.01});
  ThreadedExecutorConfig config;
  config.max_duration_s = 10.0;
  ThreadedExecutor ex(b.build(), config);
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kFailed);
  EXPECT_EQ(r.failed_component, "planner");
  EXPECT_THAT(r.error, ::testing::HasSubstr("stalled: its step has run for"));
  EXPECT_THAT(r.error, ::testing::HasSubstr("stall_timeout_s 0.1 s"));
  EXPECT_EQ(r.stats[0].steps, 4u) << "the stalled step finished; no step after it";
  EXPECT_EQ(other.shutdowns, 1);
}

TEST(ThreadedExecutor, OverrunningEveryPeriodFailsTheRunAfterTheLimit) {
  struct Overrunner final : Component {
    bool step(Context&) override {
      std::this_thread::sleep_for(std::chrono::milliseconds(15));  // period 10 ms
      return true;
    }
  };
  GraphBuilder b;
  b.add<Overrunner>("mapping", ScheduleConfig{.period_s = 0.01, .max_consecutive_overruns = 5});
  ThreadedExecutorConfig config;
  config.max_duration_s = 10.0;
  ThreadedExecutor ex(b.build(), config);
  const RunResult r = ex.run();
  EXPECT_EQ(r.status, RunStatus::kFailed);
  EXPECT_EQ(r.failed_component, "mapping");
  EXPECT_THAT(r.error, ::testing::HasSubstr("overran its period of 0.01 s 5 times in a row"));
  EXPECT_EQ(r.stats[0].overruns, 5u);
  EXPECT_EQ(r.stats[0].steps, 5u);
}

TEST(ThreadedExecutor, FaultLimitsOutOfRangeAreRejected) {
  for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(validate(ScheduleConfig{.stall_timeout_s = bad}, "c"), std::invalid_argument);
    EXPECT_THROW(validate(ScheduleConfig{.deadline_s = bad}, "c"), std::invalid_argument);
  }
}

TEST(ExternalClock, MovesOnlyForward) {
  ExternalClock clock;
  EXPECT_FALSE(clock.started());
  EXPECT_EQ(clock.now_s(), 0.0);
  clock.advance_to(2.0);
  clock.advance_to(1.0);
  clock.advance_to(std::numeric_limits<double>::quiet_NaN());
  clock.advance_to(std::numeric_limits<double>::infinity());
  EXPECT_TRUE(clock.started());
  EXPECT_EQ(clock.now_s(), 2.0);
  EXPECT_EQ(clock.start_s(), 2.0);
  clock.advance_to(2.5);
  EXPECT_EQ(clock.start_s(), 2.0) << "the start is the first advance's time";
  std::atomic<bool> cancel{false};
  EXPECT_TRUE(clock.wait_until(2.0, cancel));
  std::thread waiter([&] { EXPECT_FALSE(clock.wait_until(5.0, cancel)); });
  clock.advance_to(3.0);
  cancel = true;
  clock.wake_all();
  waiter.join();
}

}  // namespace
}  // namespace vantage::runtime
