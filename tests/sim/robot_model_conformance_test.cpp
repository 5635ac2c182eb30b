// The conformance test every RobotModel must pass. To add a model, add a factory to
// kRobotModels at the bottom; every TEST_P below then runs on it.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "vantage/sim/free_flyer.hpp"
#include "vantage/sim/robot_model.hpp"

namespace vantage::sim {
namespace {

struct RobotModelFactory {
  std::string name;
  std::function<RobotModelPtr()> make;
};
void PrintTo(const RobotModelFactory& f, std::ostream* os) {
  *os << f.name;
}

class RobotModelConformance : public ::testing::TestWithParam<RobotModelFactory> {
 protected:
  void SetUp() override { model_ = GetParam().make(); }
  // Random configurations within bounds.
  std::vector<Configuration> samples(int n, std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::vector<Configuration> out;
    for (int i = 0; i < n; ++i) out.push_back(model_->random_configuration(rng));
    return out;
  }
  RobotModelPtr model_;
};

TEST_P(RobotModelConformance, RandomConfigurationsAreValidAndWithinBounds) {
  for (const Configuration& q : samples(200, 1)) {
    ASSERT_EQ(q.size(), model_->configuration_size());
    ASSERT_TRUE(model_->is_valid(q));
    ASSERT_TRUE(model_->within_bounds(q));
    ASSERT_TRUE(is_valid_pose(model_->camera_body_pose(q)));
    ASSERT_TRUE(is_valid_pose(model_->camera_pose(q)));
  }
  EXPECT_FALSE(model_->is_valid(Configuration::Constant(model_->configuration_size(), NAN)));
  EXPECT_FALSE(model_->is_valid(Configuration::Zero(model_->configuration_size() + 1)));
}

TEST_P(RobotModelConformance, CameraPoseIsBodyPoseInTheOpticalConvention) {
  for (const Configuration& q : samples(50, 2)) {
    const Isometry3 B = model_->camera_body_pose(q), C = model_->camera_pose(q);
    EXPECT_TRUE(C.translation().isApprox(B.translation(), 1e-12));
    // Optical z (forward) = body x; optical x (right) = -body y.
    EXPECT_TRUE(C.linear().col(2).isApprox(B.linear().col(0), 1e-12));
    EXPECT_TRUE(C.linear().col(0).isApprox(-B.linear().col(1), 1e-12));
  }
}

TEST_P(RobotModelConformance, DistanceIsAMetricInMeterEquivalents) {
  const auto qs = samples(30, 3);
  for (std::size_t i = 0; i < qs.size(); ++i) {
    EXPECT_NEAR(model_->distance(qs[i], qs[i]), 0.0, 1e-9);
    for (std::size_t j = 0; j < qs.size(); ++j) {
      const double d = model_->distance(qs[i], qs[j]);
      EXPECT_GE(d, 0.0);
      EXPECT_NEAR(d, model_->distance(qs[j], qs[i]), 1e-9);
      const std::size_t k = (i + j + 1) % qs.size();
      EXPECT_LE(model_->distance(qs[i], qs[k]), d + model_->distance(qs[j], qs[k]) + 1e-9);
    }
  }
}

TEST_P(RobotModelConformance, DistanceBoundsTheCameraMotionOfEquationOne) {
  // The distance is at least the camera translation (the arm may add joint terms, never less).
  const auto qs = samples(40, 4);
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    const Isometry3 a = model_->camera_pose(qs[i]), b = model_->camera_pose(qs[i + 1]);
    EXPECT_GE(model_->distance(qs[i], qs[i + 1]) + 1e-9,
              (a.translation() - b.translation()).norm());
  }
}

TEST_P(RobotModelConformance, InterpolationHitsTheEndpointsAndIsContinuous) {
  const auto qs = samples(20, 5);
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    const Configuration& a = qs[i];
    const Configuration& b = qs[i + 1];
    EXPECT_NEAR(model_->distance(model_->interpolate(a, b, 0.0), a), 0.0, 1e-9);
    EXPECT_NEAR(model_->distance(model_->interpolate(a, b, 1.0), b), 0.0, 1e-9);
    const double total = model_->distance(a, b);
    Configuration prev = a;
    double path = 0.0;
    const int steps = 50;
    for (int s = 1; s <= steps; ++s) {
      const Configuration q = model_->interpolate(a, b, static_cast<double>(s) / steps);
      ASSERT_TRUE(model_->is_valid(q));
      EXPECT_TRUE(model_->within_bounds(q));  // bounds are convex in configuration space
      const double step = model_->distance(prev, q);
      EXPECT_LE(step, 4.0 * total / steps + 1e-9) << "jump at t = " << s;
      path += step;
      prev = q;
    }
    EXPECT_GE(path + 1e-9, total);
  }
}

TEST_P(RobotModelConformance, InverseKinematicsReproducesReachablePoses) {
  for (const Configuration& q : samples(30, 6)) {
    const Isometry3 T = model_->camera_pose(q);
    const auto ik = model_->configuration_for_camera_pose(T, q);
    ASSERT_TRUE(ik.has_value());
    EXPECT_TRUE(model_->within_bounds(*ik));
    EXPECT_LT(pose_distance_me(model_->camera_pose(*ik), T), 1e-6);
  }
}

TEST_P(RobotModelConformance, CollisionGeometryIsNonEmptyAndContainsTheCamera) {
  std::vector<CollisionSphere> spheres;
  for (const Configuration& q : samples(30, 7)) {
    model_->collision_spheres(q, spheres);
    ASSERT_FALSE(spheres.empty());
    bool covers_camera = false;
    for (const CollisionSphere& s : spheres) {
      EXPECT_GT(s.radius_m, 0.0);
      EXPECT_TRUE(s.center_W.allFinite());
      covers_camera |=
          (s.center_W - model_->camera_pose(q).translation()).norm() <= s.radius_m + 1e-9;
    }
    EXPECT_TRUE(covers_camera);
  }
}

const RobotModelFactory kRobotModels[] = {
    {"free_flyer",
     [] {
       return std::make_shared<FreeFlyer>(
           FreeFlyerConfig{Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}, 0.1});
     }},
};

INSTANTIATE_TEST_SUITE_P(AllRobotModels, RobotModelConformance, ::testing::ValuesIn(kRobotModels),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace vantage::sim
