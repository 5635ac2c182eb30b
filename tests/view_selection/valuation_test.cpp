// The built-in valuations of valuation.cpp by their equations: distance-to-cam (eq. 1) and
// COMBINED-CHDET-CAMDIST (eq. 5), on one candidate per target.
#include "vantage/view_selection/valuation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analytic_map.hpp"
#include "valuation_test_util.hpp"
#include "vantage/robot/free_flyer.hpp"

namespace vantage::view_selection {
namespace {

using testing::camera_at;

class ValuationTest : public ::testing::Test {
 protected:
  ValuationTest() { map.known = Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}; }
  // One target per pose (target i on mesh triangle i), one candidate each.
  std::vector<double> evaluate(Valuation& v, const ObjectContext* objects) {
    ValuationInput in = case_.input(map, poses, here, robot, nullptr, &start);
    for (std::uint32_t i = 0; i < case_.targets.size(); ++i) case_.targets[i].triangle = i;
    in.objects = objects;
    std::vector<double> values(poses.size(), -1.0);
    v.evaluate(in, values);
    return values;
  }
  double pose_distance(std::size_t i) const { return pose_distance_me(here, poses[i]); }

  testing::AnalyticMap map;
  robot::FreeFlyer robot{{Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}, 0.1}};
  Isometry3 here = camera_at(Vec3(-0.5, 0.0, 1.0), Vec3::UnitX());
  robot::Configuration start = robot::FreeFlyer::configuration_from_pose(body_from_optical(here));
  std::vector<Isometry3> poses = {camera_at(Vec3(0.3, 0.0, 1.0), Vec3::UnitX()),
                                  camera_at(Vec3(-0.5, 0.4, 1.2), Vec3::UnitY()),
                                  camera_at(Vec3(0.5, -0.5, 0.8), -Vec3::UnitX())};
  testing::OnePosePerTarget case_;
};

TEST_F(ValuationTest, DistanceToCamIsEquation1) {
  DistanceToCamValuation v;
  const auto values = evaluate(v, nullptr);
  for (std::size_t i = 0; i < poses.size(); ++i)
    EXPECT_NEAR(values[i], std::exp(-pose_distance(i)), 1e-12) << i;
}

TEST_F(ValuationTest, CombinedIsEquation5WithTheGeodesicDistanceToWhatChanged) {
  const double inf = std::numeric_limits<double>::infinity();
  // Triangles 0 and 1 have geodesics (0.05 m, 0.2 m); triangle 2 lies beyond the geodesic's
  // 0.25 m range: its straight line to the nearest changed centroid (1.2 m) stands in.
  const std::vector<double> geodesic = {0.05, 0.2, inf};
  const std::vector<Vec3> changed = {poses[2].translation() + Vec3(0.0, 1.2, 0.0)};
  const ObjectContext objects{geodesic, changed, 0.25};
  CombinedChdetCamdistValuation v;
  const auto values = evaluate(v, &objects);
  EXPECT_NEAR(values[0], std::exp(-0.05 - 0.4 * pose_distance(0)), 1e-12);
  EXPECT_NEAR(values[1], std::exp(-0.2 - 0.4 * pose_distance(1)), 1e-12);
  EXPECT_NEAR(values[2], std::exp(-1.2 - 0.4 * pose_distance(2)), 1e-12);

  // Nothing changed, or no object modeling: D_m is capped at 10 everywhere, so the values
  // order the targets as distance-to-cam does.
  const std::vector<double> none(3, inf);
  const ObjectContext nothing{none, {}, 0.25};
  for (const ObjectContext* o : {&nothing, static_cast<const ObjectContext*>(nullptr)}) {
    const auto flat = evaluate(v, o);
    for (std::size_t i = 0; i < poses.size(); ++i)
      EXPECT_NEAR(flat[i], std::exp(-10.0 - 0.4 * pose_distance(i)), 1e-15) << i;
  }
}

TEST_F(ValuationTest, CombinedCountsDistanceInItsUnit) {
  const std::vector<double> geodesic = {0.05, 0.2, 2.0};
  const ObjectContext objects{geodesic, {}, 0.25};
  // In decimetres: 0.5, 2, and 20 capped at 10.
  CombinedChdetCamdistValuation v(0.1);
  const auto values = evaluate(v, &objects);
  EXPECT_NEAR(values[0], std::exp(-0.5 - 0.4 * pose_distance(0)), 1e-12);
  EXPECT_NEAR(values[1], std::exp(-2.0 - 0.4 * pose_distance(1)), 1e-12);
  EXPECT_NEAR(values[2], std::exp(-10.0 - 0.4 * pose_distance(2)), 1e-15);
  // The registry passes valuation_options.combined_chdet_camdist.distance_unit_m on.
  ValuationSetup setup;
  setup.options.combined_distance_unit_m = 0.1;
  const auto made = ValuationRegistry::instance().create("combined-chdet-camdist", setup);
  EXPECT_EQ(evaluate(*made, &objects), values);
}

}  // namespace
}  // namespace vantage::view_selection
