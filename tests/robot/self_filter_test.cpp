#include "vantage/robot/self_filter.hpp"

#include <gtest/gtest.h>

#include "vantage/common/ray_caster.hpp"
#include "vantage/robot/serial_arm.hpp"

namespace vantage::robot {
namespace {

DepthFrame flat_frame(float depth_m) {
  DepthFrame f;
  f.intrinsics.width_px = 160;
  f.intrinsics.height_px = 120;
  f.intrinsics.fx_px = f.intrinsics.fy_px = 131.25;
  f.intrinsics.cx_px = 79.5;
  f.intrinsics.cy_px = 59.5;
  f.depth_m.assign(160 * 120, depth_m);
  return f;
}

TEST(SelfFilter, DropsThePixelsBehindASphereAndKeepsTheRest) {
  DepthFrame f = flat_frame(2.0f);
  // A 0.1 m sphere 1 m straight ahead: it covers a disc of about 0.1 * 131 / 1 = 13 px radius.
  const CollisionSphere s{Vec3(0, 0, 1.0), 0.1};
  const SelfFilterStats st = filter_robot_pixels(std::span(&s, 1), 0.02, f);
  EXPECT_EQ(f.depth_at(80, 60), 0.0f);
  EXPECT_EQ(f.depth_at(80 + 10, 60), 0.0f);
  EXPECT_EQ(f.depth_at(80 + 16, 60), 2.0f);
  EXPECT_EQ(f.depth_at(0, 0), 2.0f);
  EXPECT_GT(st.pixels_dropped, 400u);  // pi * 13^2 = 530
  EXPECT_LT(st.pixels_dropped, 700u);
  std::size_t zero = 0;
  for (float z : f.depth_m) zero += z == 0.0f;
  EXPECT_EQ(zero, st.pixels_dropped);
}

TEST(SelfFilter, KeepsWhatIsInFrontOfTheRobotAndSkipsTheCameraHousing) {
  DepthFrame f = flat_frame(0.6f);  // something 0.6 m away, in front of a sphere at 1 m
  const CollisionSphere spheres[] = {{Vec3(0, 0, 1.0), 0.1}, {Vec3(0, 0, 0.02), 0.05}};
  EXPECT_EQ(filter_robot_pixels(spheres, 0.02, f).pixels_dropped, 0u);
  // Spheres behind the camera plane drop nothing either, even one that reaches past it.
  const CollisionSphere behind[] = {{Vec3(0, 0, -0.5), 0.2}, {Vec3(0.03, 0, -0.02), 0.032}};
  EXPECT_EQ(filter_robot_pixels(behind, 0.02, f).pixels_dropped, 0u);
}

TEST(SelfFilter, TheWamSeesNoneOfItselfOnceFiltered) {
  SerialArmConfig c;
  c.T_W_base = make_pose(Vec3(0, 0, 0.346), Vec3::Zero());
  const auto arm = SerialArm::from_urdf(
      std::filesystem::path(VANTAGE_SOURCE_DIR) / "config" / "robots" / "wam7.urdf", "camera", c);
  // The camera looks back along the arm at its own elbow and shoulder.
  Configuration q(7);
  q << 0.0, 0.9, 0.0, 2.6, 0.0, 1.4, 0.0;
  std::vector<Isometry3> poses;
  arm->link_poses(q, poses);
  const LinkMeshes meshes(arm->chain());
  std::vector<Vec3> vertices;
  meshes.vertices_at(poses, vertices);
  ASSERT_EQ(vertices.size(), meshes.vertex_count());
  const RayCaster caster(vertices, meshes.triangles());
  DepthFrame f = flat_frame(0.0f);
  f.T_W_C = arm->camera_pose(q);
  ImageHits hits;
  caster.render(f.T_W_C, f.intrinsics, 10.0, hits, false);
  std::size_t robot_pixels = 0;
  for (std::size_t i = 0; i < f.depth_m.size(); ++i) {
    f.depth_m[i] = hits.z_m[i];
    robot_pixels += hits.z_m[i] > 0.0f;
  }
  ASSERT_GT(robot_pixels, 100u) << "the pose should show the arm";
  std::vector<CollisionSphere> spheres;
  arm->collision_spheres(q, spheres);
  filter_robot_pixels(spheres, 0.02, f);
  for (std::size_t i = 0; i < f.depth_m.size(); ++i) ASSERT_EQ(f.depth_m[i], 0.0f) << i;
}

}  // namespace
}  // namespace vantage::robot
