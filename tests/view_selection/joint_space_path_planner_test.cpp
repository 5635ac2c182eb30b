#include "vantage/view_selection/joint_space_path_planner.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "analytic_map.hpp"
#include "vantage/robot/serial_arm.hpp"
#include "vantage/view_selection/planner.hpp"

namespace vantage::view_selection {
namespace {

// The WAM with its shoulder 0.35 m above the floor at the origin, in a known 2 x 2 x 2 m room.
class JointSpacePathPlannerTest : public ::testing::Test {
 protected:
  JointSpacePathPlannerTest() {
    robot::SerialArmConfig c;
    c.T_W_base = make_pose(Vec3(0, 0, 0.346), Vec3::Zero());
    arm = robot::SerialArm::from_urdf(
        std::filesystem::path(VANTAGE_SOURCE_DIR) / "config" / "robots" / "wam7.urdf", "camera", c);
    map.known = Aabb{Vec3(-1, -1, -0.1), Vec3(1, 1, 2)};
    map.voxel_m = 0.04;
    // A wall in front of the arm, up to 0.95 m: swinging the low, reaching arm from one side to
    // the other hits it; lifting the arm over it does not.
    map.obstacles.push_back({Vec3(0.45, -0.08, -0.1), Vec3(0.75, 0.08, 0.95)});
  }
  robot::Configuration q(std::initializer_list<double> v) {
    return Eigen::Map<const Eigen::VectorXd>(std::data(v), static_cast<Eigen::Index>(v.size()));
  }
  std::shared_ptr<const robot::SerialArm> arm;
  testing::AnalyticMap map;
  std::vector<robot::CollisionSphere> scratch;
  // Reaching forward and low, to the right and to the left of the wall.
  robot::Configuration start = q({-0.7, 1.3, 0, 1.0, 0, 0.6, 0});
  robot::Configuration goal = q({0.7, 1.3, 0, 1.0, 0, 0.6, 0});
};

TEST_F(JointSpacePathPlannerTest, GoesOverAWallThatBlocksTheStraightJointPath) {
  ASSERT_TRUE(InterpolationPlanner::is_collision_free(*arm, map, start, scratch));
  ASSERT_TRUE(InterpolationPlanner::is_collision_free(*arm, map, goal, scratch));
  int checks = 0;
  ASSERT_EQ(InterpolationPlanner::check_motion(*arm, map, start, goal, 1.0, scratch, checks),
            PlanStatus::kInCollision);

  PathPlannerConfig config;
  config.method = PathPlannerMethod::kRrtConnect;
  config.rrt_max_iterations = 5000;
  JointSpacePathPlanner planner(config);
  const PathResult r = planner.plan(start, goal, *arm, map);
  ASSERT_EQ(r.status, PathStatus::kFound) << to_string(r.status);
  ASSERT_FALSE(r.waypoints.empty());
  EXPECT_EQ(r.waypoints.back(), goal);
  robot::Configuration from = start;
  double length = 0.0;
  for (const robot::Configuration& w : r.waypoints) {
    EXPECT_TRUE(arm->within_bounds(w));
    EXPECT_EQ(InterpolationPlanner::check_motion(*arm, map, from, w, 1.0, scratch, checks),
              PlanStatus::kSuccess);
    length += arm->path_length(from, w);
    from = w;
  }
  EXPECT_NEAR(r.length_me, length, 1e-9);
  EXPECT_GE(r.waypoints.size(), 2u);  // the straight leg is blocked

  // The same inputs plan the same path (seeded sampling, an iteration budget, no clock).
  JointSpacePathPlanner again(config);
  const PathResult r2 = again.plan(start, goal, *arm, map);
  ASSERT_EQ(r2.status, PathStatus::kFound);
  ASSERT_EQ(r2.waypoints.size(), r.waypoints.size());
  for (std::size_t i = 0; i < r.waypoints.size(); ++i) EXPECT_EQ(r2.waypoints[i], r.waypoints[i]);
}

TEST_F(JointSpacePathPlannerTest, GivesUpAfterItsIterationBudget) {
  PathPlannerConfig config;
  config.method = PathPlannerMethod::kRrtConnect;
  config.rrt_max_iterations = 1;
  JointSpacePathPlanner planner(config);
  const PathResult r = planner.plan(start, goal, *arm, map);
  EXPECT_EQ(r.status, PathStatus::kGaveUp);
  EXPECT_TRUE(r.waypoints.empty());
}

TEST_F(JointSpacePathPlannerTest, AnEndpointInCollisionIsInvalid) {
  JointSpacePathPlanner planner;
  // Straight down into the floor (unseen below -0.1 m).
  const robot::Configuration down = q({0, 2.0, 0, 0.5, 0, 0.5, 0});
  ASSERT_FALSE(InterpolationPlanner::is_collision_free(*arm, map, down, scratch));
  EXPECT_EQ(planner.plan(start, down, *arm, map).status, PathStatus::kInvalidEndpoint);
  EXPECT_EQ(planner.plan(down, start, *arm, map).status, PathStatus::kInvalidEndpoint);
}

TEST_F(JointSpacePathPlannerTest, MakePathPlannerFollowsTheMethod) {
  PathPlannerConfig config;
  EXPECT_NE(dynamic_cast<LatticePathPlanner*>(make_path_planner(config).get()), nullptr);
  config.method = PathPlannerMethod::kRrtConnect;
  EXPECT_NE(dynamic_cast<JointSpacePathPlanner*>(make_path_planner(config).get()), nullptr);
  config.rrt_range = 0.0;
  EXPECT_THROW(make_path_planner(config), std::invalid_argument);
}

// The wall-clock budget ends a search that the iteration budget would let run on.
TEST_F(JointSpacePathPlannerTest, GivesUpWhenItsTimeIsSpent) {
  PathPlannerConfig config;
  config.method = PathPlannerMethod::kRrtConnect;
  config.rrt_max_iterations = 10000000;
  config.rrt_max_time_s = 1e-9;
  JointSpacePathPlanner planner(config);
  const PathResult r = planner.plan(start, goal, *arm, map);
  EXPECT_EQ(r.status, PathStatus::kGaveUp);
  EXPECT_LT(r.expanded_nodes, 1000);
  config.rrt_max_time_s = -1.0;
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::view_selection
