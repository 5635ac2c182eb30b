#include "vantage/view_selection/global_tour_valuation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>

#include "analytic_map.hpp"
#include "small_world.hpp"

namespace vantage::view_selection {
namespace {

using testing::small_world;

// A 10 m x 2 m free hall; targets on the floor in groups (clusters) at the given x, each seen
// from 0.6 m above; the camera starts at x = 0, 0.6 m up, looking down.
struct Hall {
  testing::AnalyticMap map;
  robot::FreeFlyer robot{robot::FreeFlyerConfig{Aabb{Vec3(-4, -1, 0), Vec3(6, 1, 2)}, 0.1}};
  std::vector<ViewTarget> targets;
  std::vector<CandidatePose> candidates;
  std::vector<std::uint32_t> candidate_begin{0};
  robot::Configuration start;
  Isometry3 T_W_C_start = Isometry3::Identity();

  explicit Hall(const std::vector<double>& cluster_x) {
    map.known = Aabb{Vec3(-4, -1, 0), Vec3(6, 1, 2)};
    const Mat3 down = look_rotation_optical(-Vec3::UnitZ());
    for (double x : cluster_x) {
      for (double dx : {-0.05, 0.05}) {
        ViewTarget t;
        t.position_W = Vec3(x + dx, 0.0, 0.05);
        t.normal_W = Vec3::UnitZ();
        t.id = static_cast<std::uint32_t>(targets.size());
        targets.push_back(t);
        CandidatePose c;
        c.T_W_C.linear() = down;
        c.T_W_C.translation() = t.position_W + Vec3(0, 0, 0.6);
        c.target = t.id;
        candidates.push_back(c);
        candidate_begin.push_back(static_cast<std::uint32_t>(candidates.size()));
      }
    }
    T_W_C_start.linear() = down;
    T_W_C_start.translation() = Vec3(0, 0, 0.65);
    start = robot.configuration_for_camera_pose(T_W_C_start, testing::at(Vec3(0, 0, 0.65))).value();
  }
  ValuationInput input() const {
    return {map, targets, candidates, candidate_begin, T_W_C_start, robot, nullptr, &start};
  }
};

std::vector<double> evaluate(Valuation& v, const ValuationInput& in) {
  std::vector<double> values(in.targets.size(), -1.0);
  v.evaluate(in, values);
  return values;
}

std::size_t best(const std::vector<double>& values) {
  return static_cast<std::size_t>(std::max_element(values.begin(), values.end()) - values.begin());
}

TEST(GlobalTourValuationTest, TakesTheFrontierBehindFirstWhereNearestFirstWouldLeaveIt) {
  // Clusters at 1, -1.1, 2, 3, 4 m: distance-to-cam picks the one at 1 m; the tour the one behind.
  const Hall hall({1.0, -1.1, 2.0, 3.0, 4.0});
  GlobalTourValuation tour;
  const std::vector<double> values = evaluate(tour, hall.input());
  EXPECT_NEAR(hall.targets[best(values)].position_W.x(), -1.1, 0.06);
  EXPECT_EQ(tour.last_stats().clusters, 5u);
  EXPECT_EQ(tour.last_stats().clusters_in_tour, 5u);
  ASSERT_EQ(tour.tour_viewpoints().size(), 5u);
  std::vector<double> visit_x;
  for (const Isometry3& T : tour.tour_viewpoints()) visit_x.push_back(T.translation().x());
  for (std::size_t i = 2; i < visit_x.size(); ++i) EXPECT_GT(visit_x[i], visit_x[i - 1]);

  DistanceToCamValuation nearest;
  EXPECT_NEAR(hall.targets[best(evaluate(nearest, hall.input()))].position_W.x(), 1.0, 0.06);
}

TEST(GlobalTourValuationTest, ACommittedFirstClusterStaysFirstWhileItLasts) {
  // From x = 0 the tour starts behind, at -1.1. Had the camera moved to 2.5 meanwhile, a fresh
  // tour would start on the right (3 or 4, then back over 2, 1 to -1.1: 6.6 m either way); the
  // running one finishes -1.1 first.
  Hall hall({1.0, -1.1, 2.0, 3.0, 4.0});
  GlobalTourOptions committing;
  committing.commit_first_cluster = true;
  GlobalTourValuation running(committing);
  (void)evaluate(running, hall.input());
  const Vec3 moved(2.5, 0.0, 0.65);
  hall.T_W_C_start.translation() = moved;
  hall.start =
      hall.robot.configuration_for_camera_pose(hall.T_W_C_start, testing::at(moved)).value();
  GlobalTourValuation fresh(committing);
  EXPECT_GT(hall.targets[best(evaluate(fresh, hall.input()))].position_W.x(), 2.9);
  EXPECT_NEAR(hall.targets[best(evaluate(running, hall.input()))].position_W.x(), -1.1, 0.06);
}

TEST(GlobalTourValuationTest, AHeadingChangeWeightKeepsTheCameraGoingTheWayItMoves) {
  // Clusters at -1.0 and 1.2 m, the camera at 0: the tour goes left first (1.0 + 2.2 m against
  // 1.2 + 2.2 m). A camera that came from the left (its last planning start at -0.5) goes on to
  // the right when turning back costs 1 m-eq. per radian (pi against 0).
  Hall hall({-1.0, 1.2});
  const auto at = [&](double x) {
    hall.T_W_C_start.translation() = Vec3(x, 0.0, 0.65);
    hall.start = hall.robot
                     .configuration_for_camera_pose(hall.T_W_C_start,
                                                    testing::at(hall.T_W_C_start.translation()))
                     .value();
  };
  GlobalTourOptions options;
  options.heading_change_weight = 1.0;
  GlobalTourValuation moving(options), fresh(options), unweighted;
  at(-0.5);
  (void)evaluate(moving, hall.input());
  (void)evaluate(unweighted, hall.input());
  at(0.0);
  EXPECT_NEAR(hall.targets[best(evaluate(moving, hall.input()))].position_W.x(), 1.2, 0.06);
  EXPECT_NEAR(hall.targets[best(evaluate(fresh, hall.input()))].position_W.x(), -1.0, 0.06);
  EXPECT_NEAR(hall.targets[best(evaluate(unweighted, hall.input()))].position_W.x(), -1.0, 0.06);
}

TEST(GlobalTourValuationTest, ALocalRadiusVisitsTheClustersNearTheCameraFirst) {
  // Clusters at 0.8, -1.1, 2, 3, 4 m: the tour takes the one behind first (1.05 m, then 5.1 m to
  // the end) and leaves 0.8 for the way back; within 1 m of the camera, 0.8 comes first.
  const Hall hall({0.8, -1.1, 2.0, 3.0, 4.0});
  GlobalTourValuation tour;
  EXPECT_NEAR(hall.targets[best(evaluate(tour, hall.input()))].position_W.x(), -1.1, 0.06);
  GlobalTourOptions options;
  options.local_radius_m = 1.0;
  GlobalTourValuation local_first(options);
  EXPECT_NEAR(hall.targets[best(evaluate(local_first, hall.input()))].position_W.x(), 0.8, 0.06);
  ASSERT_EQ(local_first.tour_viewpoints().size(), 5u);
  EXPECT_NEAR(local_first.tour_viewpoints()[1].translation().x(), -1.1, 0.06);
}

TEST(GlobalTourValuationTest, TheFirstClusterOfTheTourOutranksEveryOtherTarget) {
  const testing::SmallWorld& w = small_world();
  GlobalTourValuation tour;
  const std::vector<double> values = evaluate(tour, w.input());
  ASSERT_FALSE(tour.tour().empty());
  const std::uint64_t first = tour.tour().front();
  const FrontierClusters& clusters = tour.clusters();
  double lowest_first = 2.0, highest_other = -1.0;
  for (std::size_t t = 0; t < values.size(); ++t) {
    const bool in_first = clusters.clusters()[clusters.cluster_of_target()[t]].id == first;
    (in_first ? lowest_first : highest_other) =
        in_first ? std::min(lowest_first, values[t]) : std::max(highest_other, values[t]);
  }
  EXPECT_GT(lowest_first, highest_other);
  // Every cluster with a viewpoint is in the tour once.
  const std::set<std::uint64_t> ids(tour.tour().begin(), tour.tour().end());
  EXPECT_EQ(ids.size(), tour.tour().size());
  EXPECT_EQ(ids.size(), tour.last_stats().clusters_in_tour);
  EXPECT_GT(tour.last_stats().clusters, 1u);
}

TEST(GlobalTourValuationTest, PathCostsBetweenClustersComeFromGridSearchesWithinTheBudget) {
  const Hall hall({1.0, -1.1, 2.0, 3.0, 4.0});
  GlobalTourOptions options;
  options.max_searches_per_update = 2;
  GlobalTourValuation tour(options);
  (void)evaluate(tour, hall.input());
  EXPECT_EQ(tour.last_stats().searches, 2u);
  EXPECT_GT(tour.last_stats().unsearched_pairs, 0u);
  for (int update = 0; update < 3; ++update) (void)evaluate(tour, hall.input());
  // After enough updates every viewpoint has been searched from: no straight-line pair left.
  EXPECT_EQ(tour.last_stats().unsearched_pairs, 0u);
}

TEST(GlobalTourValuationTest, ClustersWithoutAReachableViewpointComeLast) {
  Hall hall({1.0, 2.0});
  // A wall across the hall at x = 1.5 cuts the second cluster off.
  hall.map.obstacles.push_back(Aabb{Vec3(1.45, -1, 0), Vec3(1.55, 1, 2)});
  GlobalTourValuation tour;
  const std::vector<double> values = evaluate(tour, hall.input());
  EXPECT_EQ(tour.last_stats().clusters_in_tour, 1u);
  EXPECT_GT(std::min(values[0], values[1]), std::max(values[2], values[3]));
}

TEST(GlobalTourValuationTest, RequiresThePlanningStart) {
  const Hall hall({1.0});
  ValuationInput in = hall.input();
  in.plan_start = nullptr;
  GlobalTourValuation tour;
  std::vector<double> values(hall.targets.size());
  EXPECT_THROW(tour.evaluate(in, values), std::invalid_argument);
  GlobalTourOptions bad;
  bad.grid_cell_m = 0.0;
  EXPECT_THROW(GlobalTourValuation{bad}, std::invalid_argument);
  bad = {};
  bad.heading_change_weight = -1.0;
  EXPECT_THROW(GlobalTourValuation{bad}, std::invalid_argument);
  bad = {};
  bad.local_radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(GlobalTourValuation{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace vantage::view_selection
