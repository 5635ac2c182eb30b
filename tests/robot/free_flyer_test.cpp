#include "vantage/robot/free_flyer.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace vantage::robot {
namespace {

FreeFlyer make_flyer() {
  return FreeFlyer({Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}, 0.1});
}

TEST(FreeFlyer, ConfigurationIsPositionAndQuaternion) {
  const FreeFlyer flyer = make_flyer();
  const Isometry3 T = make_pose(Vec3(0.1, -0.2, 1.0), Vec3(0.0, 0.3, 1.5708));
  const Configuration q = FreeFlyer::configuration_from_pose(T);
  ASSERT_EQ(q.size(), 7);
  EXPECT_TRUE(flyer.is_valid(q));
  EXPECT_TRUE(flyer.camera_body_pose(q).isApprox(T, 1e-12));
  // The optical frame looks along body x: +y here, tilted 0.3 rad down.
  const Vec3 z_C = flyer.camera_pose(q).linear().col(2);
  EXPECT_NEAR(z_C.y(), std::cos(0.3), 1e-4);
  EXPECT_NEAR(z_C.z(), -std::sin(0.3), 1e-4);
  Configuration bad = q;
  bad[3] = 2.0;
  EXPECT_FALSE(flyer.is_valid(bad));
  EXPECT_FALSE(flyer.is_valid(Configuration::Zero(6)));
}

TEST(FreeFlyer, DistanceIsEquationOne) {
  const FreeFlyer flyer = make_flyer();
  const Configuration a =
      FreeFlyer::configuration_from_pose(make_pose(Vec3(0, 0, 1), Vec3::Zero()));
  const Configuration b =
      FreeFlyer::configuration_from_pose(make_pose(Vec3(0.3, 0.4, 1), Vec3(0, 0, 0.8)));
  EXPECT_NEAR(flyer.distance(a, b), 0.5 + 0.5 * 0.8, 1e-9);
}

TEST(FreeFlyer, InterpolationIsLerpPlusSlerp) {
  const FreeFlyer flyer = make_flyer();
  const Configuration a =
      FreeFlyer::configuration_from_pose(make_pose(Vec3(0, 0, 1), Vec3::Zero()));
  const Configuration b =
      FreeFlyer::configuration_from_pose(make_pose(Vec3(0.6, 0, 1.3), Vec3(0, 0, 2.0)));
  const Configuration m = flyer.interpolate(a, b, 0.25);
  const Isometry3 T = flyer.camera_body_pose(m);
  EXPECT_TRUE(T.translation().isApprox(Vec3(0.15, 0, 1.075), 1e-12));
  EXPECT_NEAR(rpy_from_rotation(T.linear()).z(), 0.5, 1e-9);
  // Distance along the path is linear in t (constant-speed geodesic).
  EXPECT_NEAR(flyer.distance(a, m), 0.25 * flyer.distance(a, b), 1e-9);
  // Slerp takes the short way round even when the quaternions have opposite signs.
  Configuration b_neg = b;
  b_neg.tail<4>() *= -1.0;
  EXPECT_TRUE(flyer.interpolate(a, b_neg, 0.25).tail<4>().isApprox(m.tail<4>(), 1e-9) ||
              flyer.interpolate(a, b_neg, 0.25).tail<4>().isApprox(-m.tail<4>(), 1e-9));
}

TEST(FreeFlyer, BoundsKeepTheSphereInsideAndCollisionIsOneSphere) {
  const FreeFlyer flyer = make_flyer();
  auto at = [](double x, double y, double z) {
    return FreeFlyer::configuration_from_pose(make_pose(Vec3(x, y, z), Vec3::Zero()));
  };
  EXPECT_TRUE(flyer.within_bounds(at(0.0, 0.0, 1.0)));
  EXPECT_TRUE(flyer.within_bounds(at(0.89, 0.0, 1.0)));
  EXPECT_FALSE(flyer.within_bounds(at(0.95, 0.0, 1.0)));
  EXPECT_FALSE(flyer.within_bounds(at(0.0, 0.0, 0.05)));
  std::vector<CollisionSphere> spheres;
  flyer.collision_spheres(at(0.2, 0.3, 0.4), spheres);
  ASSERT_EQ(spheres.size(), 1u);
  EXPECT_EQ(spheres[0].center_W, Vec3(0.2, 0.3, 0.4));
  EXPECT_EQ(spheres[0].radius_m, 0.1);
  EXPECT_THROW(FreeFlyer({Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}, 0.0}), std::invalid_argument);
  EXPECT_THROW(FreeFlyer({Aabb{Vec3(0, 0, 0), Vec3(0.1, 1, 1)}, 0.1}), std::invalid_argument);
}

TEST(FreeFlyer, InverseKinematicsIsExactInsideTheBounds) {
  const FreeFlyer flyer = make_flyer();
  Isometry3 T_W_C = Isometry3::Identity();
  T_W_C.linear() = look_rotation_optical(Vec3(1, 1, -0.5).normalized());
  T_W_C.translation() = Vec3(0.2, -0.3, 1.1);
  const auto q = flyer.configuration_for_camera_pose(T_W_C, Configuration());
  ASSERT_TRUE(q.has_value());
  EXPECT_TRUE(flyer.camera_pose(*q).isApprox(T_W_C, 1e-9));
  T_W_C.translation() = Vec3(2.0, 0, 1);
  EXPECT_FALSE(flyer.configuration_for_camera_pose(T_W_C, Configuration()).has_value());
}

}  // namespace
}  // namespace vantage::robot
