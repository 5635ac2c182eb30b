#include "vantage/view_selection/path_planner.hpp"

#include <gtest/gtest.h>

#include "analytic_map.hpp"
#include "vantage/robot/free_flyer.hpp"
#include "vantage/view_selection/planner.hpp"

namespace vantage::view_selection {
namespace {

using testing::at;

class PathPlannerTest : public ::testing::Test {
 protected:
  robot::FreeFlyer robot{{Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}, 0.1}};
  testing::AnalyticMap map;
  std::vector<robot::CollisionSphere> scratch;
};

TEST_F(PathPlannerTest, GoesThroughTheGapOfAWallThatBlocksTheStraightPath) {
  map.obstacles.push_back({Vec3(-0.05, -1, 0), Vec3(0.05, 0.4, 2)});  // gap for y > 0.4
  const auto start = at(Vec3(-0.5, 0, 1)), goal = at(Vec3(0.5, 0, 1), 1.0);
  int checks = 0;
  ASSERT_EQ(InterpolationPlanner::check_motion(robot, map, start, goal, 1.0, scratch, checks),
            PlanStatus::kInCollision);

  LatticePathPlanner planner;
  const PathResult r = planner.plan(start, goal, robot, map);
  ASSERT_EQ(r.status, PathStatus::kFound) << to_string(r.status);
  ASSERT_FALSE(r.waypoints.empty());
  EXPECT_EQ(r.waypoints.back(), goal);
  // Every leg passes the interpolation planner's own check, and the path goes round the wall.
  robot::Configuration from = start;
  double max_y = -1.0, length = 0.0;
  for (const robot::Configuration& q : r.waypoints) {
    EXPECT_EQ(InterpolationPlanner::check_motion(robot, map, from, q, 1.0, scratch, checks),
              PlanStatus::kSuccess);
    max_y = std::max(max_y, q[1]);
    length += robot.distance(from, q);
    from = q;
  }
  EXPECT_GT(max_y, 0.4);
  EXPECT_NEAR(r.length_me, length, 1e-9);
  EXPECT_GT(r.length_me, robot.distance(start, goal));
  // Shortcutting leaves a few legs, not one per lattice cell.
  EXPECT_LE(r.waypoints.size(), 4u);
}

TEST_F(PathPlannerTest, AnEnclosedGoalHasNoPath) {
  // A closed box of walls around the goal; inside it is free.
  map.obstacles.push_back({Vec3(0.1, -0.6, 0.4), Vec3(0.15, 0.6, 1.6)});
  map.obstacles.push_back({Vec3(0.85, -0.6, 0.4), Vec3(0.9, 0.6, 1.6)});
  map.obstacles.push_back({Vec3(0.1, -0.65, 0.4), Vec3(0.9, -0.6, 1.6)});
  map.obstacles.push_back({Vec3(0.1, 0.6, 0.4), Vec3(0.9, 0.65, 1.6)});
  map.obstacles.push_back({Vec3(0.1, -0.65, 0.35), Vec3(0.9, 0.65, 0.4)});
  map.obstacles.push_back({Vec3(0.1, -0.65, 1.6), Vec3(0.9, 0.65, 1.65)});
  const auto start = at(Vec3(-0.6, 0, 1)), goal = at(Vec3(0.5, 0, 1));
  PathPlannerConfig config;
  config.max_expanded_nodes = 1000000;
  LatticePathPlanner planner(config);
  const PathResult r = planner.plan(start, goal, robot, map);
  EXPECT_EQ(r.status, PathStatus::kNoPath);
  EXPECT_TRUE(r.waypoints.empty());
  EXPECT_GT(r.expanded_nodes, 100);

  // The search explored the start's whole component: another goal in the box is known to be out
  // of reach (answered without a search), one outside it is not, nor is anything from another
  // start or after the map changed.
  const auto other_in_box = at(Vec3(0.5, 0.3, 1.2));
  const auto outside = at(Vec3(-0.6, 0.5, 0.6));
  EXPECT_TRUE(planner.proven_unreachable(start, robot, Vec3(0.5, 0.3, 1.2)));
  EXPECT_FALSE(planner.proven_unreachable(start, robot, Vec3(-0.6, 0.5, 0.6)));
  EXPECT_FALSE(planner.proven_unreachable(at(Vec3(-0.6, 0.1, 1)), robot, Vec3(0.5, 0.3, 1.2)));
  const PathResult again = planner.plan(start, other_in_box, robot, map);
  EXPECT_EQ(again.status, PathStatus::kNoPath);
  EXPECT_EQ(again.expanded_nodes, 0);
  EXPECT_EQ(planner.plan(start, outside, robot, map).status, PathStatus::kFound);
  planner.forget_map();
  EXPECT_FALSE(planner.proven_unreachable(start, robot, Vec3(0.5, 0.3, 1.2)));
}

TEST_F(PathPlannerTest, GivesUpAfterItsBudget) {
  map.obstacles.push_back({Vec3(-0.05, -1, 0), Vec3(0.05, 0.4, 2)});
  PathPlannerConfig config;
  config.max_expanded_nodes = 5;
  LatticePathPlanner planner(config);
  const PathResult r = planner.plan(at(Vec3(-0.5, 0, 1)), at(Vec3(0.5, 0, 1)), robot, map);
  EXPECT_EQ(r.status, PathStatus::kGaveUp);
}

TEST_F(PathPlannerTest, GoalInCollisionOrUnseenIsAnInvalidEndpoint) {
  map.known = Aabb{Vec3(-1, -1, 0), Vec3(0.2, 1, 2)};
  LatticePathPlanner planner;
  EXPECT_EQ(planner.plan(at(Vec3(-0.5, 0, 1)), at(Vec3(0.6, 0, 1)), robot, map).status,
            PathStatus::kInvalidEndpoint);
}

TEST_F(PathPlannerTest, ConfigRejectsBadValues) {
  PathPlannerConfig config;
  config.cell_m = 0.0;
  EXPECT_THROW(LatticePathPlanner{config}, std::invalid_argument);
  config = {};
  config.max_expanded_nodes = 0;
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::view_selection
