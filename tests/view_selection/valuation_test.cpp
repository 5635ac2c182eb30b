// The built-in valuations of valuation.cpp by their equations: distance-to-cam (eq. 1) and
// COMBINED-CHDET-CAMDIST (eq. 5), on one candidate per target.
#include "vantage/view_selection/valuation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "analytic_map.hpp"
#include "valuation_test_util.hpp"
#include "vantage/robot/free_flyer.hpp"
#include "vantage/robot/serial_arm.hpp"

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

// An arm's IK leaves the roll about the optical axis free (it keeps the camera's own), so eq. 1
// to a view counts no roll: a view rolled by pi but 0.3 m away is nearer than an upright one
// 0.4 m away. The free-flyer, which takes the view's roll, ranks them the other way.
TEST_F(ValuationTest, DistanceToCamCountsTheRollOnlyForARobotThatTakesIt) {
  robot::SerialArmConfig config;
  config.T_W_base = make_pose(Vec3(0.0, 0.0, 0.5), Vec3::Zero());
  const auto arm = robot::SerialArm::from_urdf(
      std::filesystem::path(VANTAGE_SOURCE_DIR) / "config/robots/wam7.urdf", "camera", config);
  const Isometry3 T_W_C = camera_at(Vec3(-0.5, 0.0, 1.0), Vec3::UnitX());
  Isometry3 rolled = T_W_C;
  rolled.translation() += Vec3(0.0, 0.3, 0.0);
  rolled.linear() = T_W_C.linear() * Eigen::AngleAxisd(M_PI, Vec3::UnitZ()).toRotationMatrix();
  Isometry3 upright = T_W_C;
  upright.translation() += Vec3(0.0, -0.4, 0.0);
  const std::vector<Isometry3> views = {rolled, upright};
  DistanceToCamValuation v;
  std::vector<double> arm_values(2, -1.0), flyer_values(2, -1.0);
  v.evaluate(case_.input(map, views, T_W_C, *arm, nullptr, &start), arm_values);
  EXPECT_NEAR(arm_values[0], std::exp(-0.3), 1e-9);
  EXPECT_NEAR(arm_values[1], std::exp(-0.4), 1e-9);
  v.evaluate(case_.input(map, views, T_W_C, robot, nullptr, &start), flyer_values);
  EXPECT_NEAR(flyer_values[0], std::exp(-0.3 - 0.5 * M_PI), 1e-9);
  EXPECT_NEAR(flyer_values[1], std::exp(-0.4), 1e-9);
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
