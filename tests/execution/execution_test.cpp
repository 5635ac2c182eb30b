#include "vantage/execution/execution.hpp"

#include <gtest/gtest.h>

#include <deque>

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

}  // namespace
}  // namespace vantage::execution
