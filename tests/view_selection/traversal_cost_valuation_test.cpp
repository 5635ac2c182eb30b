#include "vantage/view_selection/traversal_cost_valuation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic_map.hpp"
#include "valuation_test_util.hpp"
#include "vantage/robot/free_flyer.hpp"

namespace vantage::view_selection {
namespace {

using testing::camera_at;

class TraversalCostValuationTest : public ::testing::Test {
 protected:
  TraversalCostValuationTest() { map.known = Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}; }
  // One target per pose, one candidate each.
  std::vector<double> evaluate(TraversalCostValuation& v, const std::vector<Isometry3>& poses) {
    std::vector<double> values(poses.size(), -1.0);
    v.evaluate(case_.input(map, poses, here, robot, nullptr, &start), values);
    return values;
  }

  testing::AnalyticMap map;
  robot::FreeFlyer robot{{Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}, 0.1}};
  // Cell centres of the 0.1 m grid over the map are at -0.95, -0.85, ...: `here` is one.
  Isometry3 here = camera_at(Vec3(-0.55, 0.05, 1.05), Vec3::UnitX());
  robot::Configuration start = robot::FreeFlyer::configuration_from_pose(body_from_optical(here));
  testing::OnePosePerTarget case_;
};

TEST_F(TraversalCostValuationTest, AStraightFreePathCostsItsLength) {
  TraversalCostValuation v;
  const auto values = evaluate(v, {camera_at(Vec3(0.55, 0.05, 1.05), Vec3::UnitX())});
  // 1.1 m along a row of cell centres, no turn.
  EXPECT_NEAR(values[0], std::exp(-1.1), 1e-9);
}

TEST_F(TraversalCostValuationTest, ACandidateBehindAWallCostsMoreThanAStraightOne) {
  TraversalCostValuation open;
  const Isometry3 goal = camera_at(Vec3(0.55, 0.05, 1.05), Vec3::UnitX());
  const double straight = evaluate(open, {goal})[0];
  // A wall across the room, open above z = 1.5: the path climbs over it.
  map.obstacles.push_back({Vec3(-0.05, -1, 0), Vec3(0.05, 1, 1.5)});
  TraversalCostValuation walled;
  const double detour = evaluate(walled, {goal})[0];
  EXPECT_GT(detour, 0.0);
  EXPECT_LT(detour, straight);
  // At least up to z = 1.6 (the sphere clears the wall's top) and down again.
  const double shortest = 2.0 * std::hypot(0.55, 1.6 - 1.05);
  EXPECT_LE(detour, std::exp(-shortest));
  EXPECT_GE(detour, std::exp(-1.3 * shortest));
}

TEST_F(TraversalCostValuationTest, UnreachableAndInfeasibleCandidatesGetZero) {
  map.obstacles.push_back({Vec3(-0.05, -1, 0), Vec3(0.05, 1, 2)});  // closes the room in two
  TraversalCostValuation v;
  const auto values = evaluate(v, {camera_at(Vec3(0.55, 0.05, 1.05), Vec3::UnitX()),  // unreachable
                                   camera_at(Vec3(-0.55, 0.05, 1.95), Vec3::UnitX()),    // collides
                                   camera_at(Vec3(-0.55, 0.55, 1.05), Vec3::UnitX())});  // fine
  EXPECT_EQ(values[0], 0.0);
  EXPECT_EQ(values[1], 0.0);
  EXPECT_NEAR(values[2], std::exp(-0.5), 1e-9);
  EXPECT_EQ(v.stats().last_candidates_scored, 2u);  // the colliding one was not routed
}

TEST_F(TraversalCostValuationTest, RotationIsPaidAtTheRotationWeight) {
  const Isometry3 turned = camera_at(here.translation(), Vec3::UnitY());  // pi / 2 in place
  TraversalCostValuation half;
  EXPECT_NEAR(evaluate(half, {turned})[0], std::exp(-0.5 * M_PI / 2), 1e-9);
  TraversalCostValuation full(TraversalCostOptions{0.1, 1.0});
  EXPECT_NEAR(evaluate(full, {turned})[0], std::exp(-M_PI / 2), 1e-9);
  EXPECT_THROW(TraversalCostValuation(TraversalCostOptions{0.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(TraversalCostValuation(TraversalCostOptions{0.1, -1.0}), std::invalid_argument);
}

TEST_F(TraversalCostValuationTest, TheGridClearanceIsTheRobotsRadius) {
  TraversalCostValuation v;
  (void)evaluate(v, {here});
  ASSERT_TRUE(v.grid().has_value());
  EXPECT_DOUBLE_EQ(v.grid()->config().clearance_m, 0.1);
  EXPECT_DOUBLE_EQ(v.grid()->config().cell_m, 0.1);
}

}  // namespace
}  // namespace vantage::view_selection
