#include "vantage/execution/execution.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <memory>
#include <string>

#include "vantage/runtime/graph.hpp"
#include "vantage/testing/allocation_counter.hpp"

#include "vantage/robot/free_flyer.hpp"

namespace vantage::execution {
namespace {

robot::Configuration at(double x, double yaw = 0.0) {
  return robot::FreeFlyer::configuration_from_pose(make_pose(Vec3(x, 0, 1), Vec3(0, 0, yaw)));
}

view_selection::Plan straight(const robot::RobotModel& robot, const robot::Configuration& a,
                              const robot::Configuration& b) {
  view_selection::Plan p;
  p.start = a;
  p.end = b;
  p.goal = b;
  p.length_me = robot.distance(a, b);
  p.reaches_goal = true;
  return p;
}

// Feeds execution plans and overrides, and keeps what it publishes.
struct Source final : runtime::Component {
  bool step(runtime::Context&) override { return false; }
  runtime::OutputPort<view_selection::Plan>& plans = add_output<view_selection::Plan>("plans");
  runtime::OutputPort<ExecutionOverride>& o = add_output<ExecutionOverride>("o");
};
struct Sink final : runtime::Component {
  bool step(runtime::Context&) override { return false; }
  runtime::InputPort<RobotState>& state = add_latest_input<RobotState>("state");
  runtime::InputPort<view_selection::PlanFeedback>& feedback =
      add_latest_input<view_selection::PlanFeedback>("feedback");
};

// An execution component between the two, D_map 0.02, starting at x = 0.
struct Wired {
  Wired() {
    runtime::GraphBuilder b;
    src = &b.add<Source>("src", {});
    exec = &b.add<ExecutionComponent>("execution", {}, ExecutionConfig{0.02}, robot, at(0.0));
    sink = &b.add<Sink>("sink", {});
    b.connect("src.plans", "execution.plans", {.capacity = 2});
    b.connect("src.o", "execution.override");
    b.connect("execution.state", "sink.state");
    b.connect("execution.feedback", "sink.feedback");
    graph = std::make_unique<runtime::Graph>(b.build());
  }
  std::shared_ptr<const robot::FreeFlyer> robot = std::make_shared<const robot::FreeFlyer>(
      robot::FreeFlyerConfig{Aabb{Vec3(-2, -2, 0), Vec3(2, 2, 2)}, 0.1});
  Source* src = nullptr;
  ExecutionComponent* exec = nullptr;
  Sink* sink = nullptr;
  std::unique_ptr<runtime::Graph> graph;
};

TEST(ExecutionTest, MovesAtMostDMapPerStepAcrossPlans) {
  auto robot = std::make_shared<const robot::FreeFlyer>(
      robot::FreeFlyerConfig{Aabb{Vec3(-2, -2, 0), Vec3(2, 2, 2)}, 0.1});
  PlanFollower follower(robot, at(0.0), 0.02);
  std::deque<view_selection::Plan> queue = {straight(*robot, at(0.0), at(0.05)),
                                            straight(*robot, at(0.05), at(0.05, 0.04))};
  auto next = [&](view_selection::Plan& p) {
    if (queue.empty()) return false;
    p = queue.front();
    queue.pop_front();
    return true;
  };
  std::vector<double> moved;
  for (int i = 0; i < 6; ++i) moved.push_back(follower.advance(next));
  // 0.05 m + 0.5 * 0.04 rad = 0.07 me in steps of 0.02: 0.02, 0.02, 0.02, 0.01, then idle.
  EXPECT_NEAR(moved[0], 0.02, 1e-9);
  EXPECT_NEAR(moved[1], 0.02, 1e-9);
  EXPECT_NEAR(moved[2], 0.02, 1e-9);
  EXPECT_NEAR(moved[3], 0.01, 1e-9);
  EXPECT_NEAR(moved[4], 0.0, 1e-12);
  EXPECT_TRUE(follower.idle());
  EXPECT_EQ(follower.plans_consumed(), 2u);
  EXPECT_NEAR(follower.distance_traveled_m(), 0.05, 1e-9);
  EXPECT_NEAR(follower.distance_traveled_me(), 0.07, 1e-9);
  EXPECT_TRUE(robot->camera_body_pose(follower.configuration())
                  .isApprox(robot->camera_body_pose(at(0.05, 0.04)), 1e-9));
}

TEST(ExecutionTest, RejectsBadSetup) {
  auto robot = std::make_shared<const robot::FreeFlyer>(
      robot::FreeFlyerConfig{Aabb{Vec3(-2, -2, 0), Vec3(2, 2, 2)}, 0.1});
  EXPECT_THROW(PlanFollower(robot, at(0.0), 0.0), std::invalid_argument);
  EXPECT_THROW(PlanFollower(robot, robot::Configuration::Zero(7), 0.02), std::invalid_argument);
  EXPECT_THROW(PlanFollower(nullptr, at(0.0), 0.02), std::invalid_argument);
}

// A restart (the robot found elsewhere after a hold) drops the plan in progress; a plan planned
// before it, starting where the robot no longer is, is dropped too; both count as consumed.
TEST(ExecutionTest, RestartDropsPlansThatNoLongerStartAtTheRobot) {
  auto robot = std::make_shared<const robot::FreeFlyer>(
      robot::FreeFlyerConfig{Aabb{Vec3(-2, -2, 0), Vec3(2, 2, 2)}, 0.1});
  PlanFollower follower(robot, at(0.0), 0.02);
  std::deque<view_selection::Plan> queue = {straight(*robot, at(0.0), at(0.1))};
  auto next = [&](view_selection::Plan& p) {
    if (queue.empty()) return false;
    p = queue.front();
    queue.pop_front();
    return true;
  };
  EXPECT_NEAR(follower.advance(next), 0.02, 1e-12);
  follower.restart(at(0.5));
  EXPECT_TRUE(follower.idle());
  EXPECT_EQ(follower.plans_consumed(), 1u);
  queue = {straight(*robot, at(0.1), at(0.2)), straight(*robot, at(0.5), at(0.6))};
  EXPECT_NEAR(follower.advance(next), 0.02, 1e-12);
  EXPECT_EQ(follower.plans_dropped(), 2u);
  EXPECT_NEAR(follower.configuration()[0], 0.52, 1e-12);
  EXPECT_THROW(follower.restart(robot::Configuration::Zero(7)), std::invalid_argument);
}

// The component under an override: held, the command stays; a restart moves it to the given
// configuration and tells view selection (PlanFeedback::restarts).
TEST(ExecutionTest, ComponentHoldsAndRestartsOnItsOverride) {
  Wired w;
  const auto& robot = w.robot;
  Source& src = *w.src;
  ExecutionComponent& exec = *w.exec;
  Sink& sink = *w.sink;
  const std::string name = "execution";
  runtime::Context ctx = runtime::ContextAccess::make(name, 0.0);
  ASSERT_TRUE(src.plans.try_push(straight(*robot, at(0.0), at(0.1))));
  ASSERT_TRUE(src.o.try_push(ExecutionOverride{.hold = true, .restart = 0, .configuration = {}}));
  exec.step(ctx);
  EXPECT_TRUE(sink.state.read().value->held);
  EXPECT_EQ(sink.state.read().value->configuration[0], 0.0);
  ASSERT_TRUE(
      src.o.try_push(ExecutionOverride{.hold = false, .restart = 1, .configuration = at(0.5)}));
  exec.step(ctx);
  const RobotState& s = *sink.state.read().value;
  EXPECT_FALSE(s.held);
  EXPECT_NEAR(s.configuration[0], 0.5, 1e-12) << "the queued plan starts elsewhere: dropped";
  const view_selection::PlanFeedback& f = *sink.feedback.read().value;
  EXPECT_EQ(f.restarts, 1u);
  EXPECT_EQ(f.plans_finished, 1u);
  EXPECT_NEAR(f.configuration[0], 0.5, 1e-12);
}

// Once running, an execution step allocates nothing on the heap: configurations are inline,
// plans are popped into a reused slot, states go into the output rings' preallocated slots.
TEST(ExecutionTest, AStepAllocatesNothingOnceRunning) {
  Wired w;
  const std::string name = "execution";
  std::uint64_t allocations = 0;
  double x = 0.0;
  for (int i = 0; i < 200; ++i) {
    // A new plan every 5 steps (0.1 m at 0.02 per step), made outside the measured step.
    if (i % 5 == 0) {
      (void)w.src->plans.try_push(straight(*w.robot, at(x), at(x + 0.1)));
      x += 0.1;
    }
    runtime::Context ctx = runtime::ContextAccess::make(name, 0.2 * i);
    vantage::testing::AllocationScope scope;
    w.exec->step(ctx);
    if (i >= 10) allocations += scope.allocations();
  }
  EXPECT_NEAR(w.sink->state.read().value->configuration[0], x, 0.1 + 1e-9);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace vantage::execution
