#include "vantage/common/camera.hpp"

#include <gtest/gtest.h>

namespace vantage {
namespace {

TEST(CameraTest, ProjectUnprojectIsIdentity) {
  const CameraIntrinsics K;
  for (double u : {0.0, 100.5, 319.5, 639.0}) {
    for (double v : {0.0, 239.5, 479.0}) {
      for (double z : {0.5, 1.7, 4.0}) {
        const Eigen::Vector2d px = K.project(K.unproject(u, v, z));
        EXPECT_NEAR(px.x(), u, 1e-9);
        EXPECT_NEAR(px.y(), v, 1e-9);
        EXPECT_NEAR(K.unproject(u, v, z).z(), z, 1e-12);
      }
    }
  }
}

TEST(CameraTest, ScaledKeepsFieldOfView) {
  const CameraIntrinsics K;
  const CameraIntrinsics k = K.scaled(0.25);
  EXPECT_EQ(k.width_px, 160);
  EXPECT_EQ(k.height_px, 120);
  // The ray through the image corner keeps its direction.
  const Vec3 big = K.unproject(-0.5, -0.5, 1.0);
  const Vec3 small = k.unproject(-0.5, -0.5, 1.0);
  EXPECT_NEAR(big.x(), small.x(), 1e-12);
  EXPECT_NEAR(big.y(), small.y(), 1e-12);
}

TEST(CameraTest, ValidateNamesTheField) {
  CameraIntrinsics K;
  EXPECT_NO_THROW(K.validate());
  K.fx_px = -1;
  try {
    K.validate();
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera.fx_px"), std::string::npos);
  }
  K = CameraIntrinsics{};
  K.max_range_m = 0.2;
  EXPECT_THROW(K.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace vantage
