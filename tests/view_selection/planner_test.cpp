#include "vantage/view_selection/planner.hpp"

#include <gtest/gtest.h>

#include "analytic_map.hpp"
#include "vantage/robot/free_flyer.hpp"

namespace vantage::view_selection {
namespace {

using testing::at;

class PlannerTest : public ::testing::Test {
 protected:
  robot::FreeFlyer robot{{Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}, 0.1}};
  testing::AnalyticMap map;
  InterpolationPlanner planner;
};

TEST_F(PlannerTest, TruncatesToTheLengthLimit) {
  const auto start = at(Vec3(-0.5, 0, 1)), goal = at(Vec3(0.5, 0, 1));
  const PlanResult r = planner.plan({start, goal, 0.3, true}, robot, map);
  ASSERT_EQ(r.status, PlanStatus::kSuccess);
  EXPECT_NEAR(r.plan.length_me, 0.3, 1e-9);
  EXPECT_FALSE(r.plan.reaches_goal);
  EXPECT_NEAR(robot.camera_body_pose(r.plan.end).translation().x(), -0.2, 1e-9);
  // Checked all the way to the goal at no more than one voxel per step.
  EXPECT_GE(r.collision_checks, 1.0 / map.voxel_m);
}

TEST_F(PlannerTest, ReachesANearGoal) {
  const auto start = at(Vec3(0, 0, 1)), goal = at(Vec3(0, 0, 1), 0.4);
  const PlanResult r = planner.plan({start, goal, 1.0, true}, robot, map);
  ASSERT_EQ(r.status, PlanStatus::kSuccess);
  EXPECT_TRUE(r.plan.reaches_goal);
  EXPECT_NEAR(r.plan.length_me, 0.5 * 0.4, 1e-9);  // rotation only: 0.5 * angle
}

TEST_F(PlannerTest, ObstacleOnThePathIsACollision) {
  map.obstacles.push_back({Vec3(-0.05, -0.5, 0), Vec3(0.05, 0.5, 2)});
  const auto start = at(Vec3(-0.5, 0, 1)), goal = at(Vec3(0.5, 0, 1));
  EXPECT_EQ(planner.plan({start, goal, 0.1, true}, robot, map).status, PlanStatus::kInCollision);
  // Extending toward an already checked goal only checks the truncated part.
  EXPECT_EQ(planner.plan({start, goal, 0.1, false}, robot, map).status, PlanStatus::kSuccess);
}

TEST_F(PlannerTest, UnseenSpaceCountsAsOccupied) {
  map.known = Aabb{Vec3(-1, -1, 0), Vec3(0.2, 1, 2)};
  const auto start = at(Vec3(-0.5, 0, 1)), goal = at(Vec3(0.5, 0, 1));
  EXPECT_EQ(planner.plan({start, goal, 2.0, true}, robot, map).status, PlanStatus::kInCollision);
}

TEST_F(PlannerTest, InvalidConfigurationIsAValue) {
  robot::Configuration bad = at(Vec3(0, 0, 1));
  bad[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(planner.plan({bad, at(Vec3(0, 0, 1)), 1.0, true}, robot, map).status,
            PlanStatus::kInvalidConfiguration);
}

}  // namespace
}  // namespace vantage::view_selection
