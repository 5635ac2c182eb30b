#include "vantage/common/geometry.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace vantage {
namespace {

TEST(GeometryTest, RpyRoundTrip) {
  for (double r : {-2.0, -0.3, 0.0, 0.7}) {
    for (double p : {-1.2, 0.0, 0.3, 1.4}) {
      for (double y : {-3.0, 0.0, 1.5708, 2.5}) {
        const Vec3 rpy = rpy_from_rotation(rotation_from_rpy(r, p, y));
        EXPECT_TRUE(rotation_from_rpy(rpy.x(), rpy.y(), rpy.z())
                        .isApprox(rotation_from_rpy(r, p, y), 1e-12));
      }
    }
  }
}

TEST(GeometryTest, BodyConventionLooksAlongYawAndPitchesDown) {
  // rpy [0, 0.3, pi/2] looks along +y, tilted 0.3 rad down (the scene-file example).
  const Isometry3 T_W_B = make_pose(Vec3::Zero(), Vec3(0.0, 0.3, std::numbers::pi / 2));
  const Isometry3 T_W_C = optical_from_body(T_W_B);
  const Vec3 forward = T_W_C.linear().col(2);
  EXPECT_NEAR(forward.x(), 0.0, 1e-12);
  EXPECT_NEAR(forward.y(), std::cos(0.3), 1e-12);
  EXPECT_NEAR(forward.z(), -std::sin(0.3), 1e-12);
  // Optical y (image down) has a negative world-z component: the image is upright.
  EXPECT_LT(T_W_C.linear().col(1).z(), 0.0);
  EXPECT_TRUE(body_from_optical(T_W_C).isApprox(T_W_B, 1e-12));
}

TEST(GeometryTest, PoseDistanceIsTranslationPlusHalfAngle) {
  const Isometry3 a = make_pose(Vec3(0, 0, 0), Vec3(0, 0, 0));
  const Isometry3 b = make_pose(Vec3(3, 4, 0), Vec3(0, 0, 1.0));
  EXPECT_NEAR(pose_distance_me(a, b), 5.0 + 0.5 * 1.0, 1e-12);
  EXPECT_NEAR(pose_distance_me(a, b, 1.0), 6.0, 1e-12);
  EXPECT_NEAR(pose_distance_me(b, b), 0.0, 1e-12);
  EXPECT_NEAR(
      rotation_angle_rad(Quat(a.linear()), Quat(make_pose(Vec3::Zero(), Vec3(0, 0, 3.0)).linear())),
      3.0, 1e-9);
}

TEST(GeometryTest, LookRotationIsUprightAndOrthonormal) {
  for (const Vec3& f :
       {Vec3(1, 0, 0), Vec3(0, 1, -0.5), Vec3(-1, 2, 0.3), Vec3(0, 0, -1), Vec3(0, 0, 1)}) {
    const Mat3 R = look_rotation_optical(f);
    EXPECT_TRUE((R.transpose() * R).isApprox(Mat3::Identity(), 1e-12));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_TRUE(R.col(2).isApprox(f.normalized(), 1e-12));
    EXPECT_LE(R.col(1).z(), 1e-12);  // image down never points up
  }
}

TEST(GeometryTest, InvalidPosesAreDetected) {
  Isometry3 T = make_pose(Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3));
  EXPECT_TRUE(is_valid_pose(T));
  Isometry3 nan = T;
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(is_valid_pose(nan));
  Isometry3 scaled = T;
  scaled.linear() *= 1.1;
  EXPECT_FALSE(is_valid_pose(scaled));
}

TEST(GeometryTest, AabbContains) {
  const Aabb box{Vec3(-1, -1, 0), Vec3(1, 1, 2)};
  EXPECT_TRUE(box.contains(Vec3(0, 0, 1)));
  EXPECT_TRUE(box.contains(Vec3(1, 1, 2)));
  EXPECT_FALSE(box.contains(Vec3(1.01, 0, 1)));
  EXPECT_TRUE(box.contains(Vec3(1.01, 0, 1), 0.02));
  EXPECT_TRUE(box.center_m().isApprox(Vec3(0, 0, 1)));
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

TEST(GeometryTest, MatrixAndQuaternionRotationAnglesAgree) {
  for (double a : {0.0, 1e-7, 0.3, 1.5, 3.0, 3.14159}) {
    const Mat3 R0 = rotation_from_rpy(0.1, -0.2, 0.3);
    const Mat3 R1 = R0 * Eigen::AngleAxisd(a, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    EXPECT_NEAR(rotation_angle_rad(R0, R1), a, 1e-9);
    EXPECT_NEAR(rotation_angle_rad(Quat(R0), Quat(R1)), a, 1e-9);
  }
}

}  // namespace
}  // namespace vantage
