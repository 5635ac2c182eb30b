// Scenes for the object modeling tests: a small room with a table block, its background map
// made with the real TSDF map from simulated camera frames, and changed versions of it (a box
// added on the table, a box removed from the floor).
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/object_modeling/change_detection.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::object_modeling::testing {

inline sim::SceneObject box(const char* name, const Vec3& size, const Vec3& position) {
  sim::SceneObject o;
  o.name = name;
  o.shape = sim::Shape::kBox;
  o.size_m = size;
  o.T_W_O.translation() = position;
  return o;
}

// The added box stands on the table top (z = 0.7); the removed box on the floor.
inline const Vec3 kAddedBoxSize(0.15, 0.15, 0.15);
inline const Vec3 kAddedBoxCenter(0.3, 0.3, 0.775);
inline const Vec3 kRemovedBoxSize(0.2, 0.2, 0.3);
inline const Vec3 kRemovedBoxCenter(-0.5, 0.45, 0.15);

// with_added: the box on the table; with_removed_box: the floor box (present in the background).
inline sim::Scene room(bool with_added, bool with_removed_box) {
  sim::Scene s;
  s.bounds = {Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 2.0)};
  s.add_room(Vec3(0.0, 0.0, 1.0), Vec3(2.0, 2.0, 2.0), Vec3(0.8, 0.6, 0.7), Vec3(0.7, 0.5, 0.6),
             Vec3(0.9, 0.8, 0.8));
  s.add_object(box("table", Vec3(0.8, 0.6, 0.7), Vec3(0.3, 0.3, 0.35)));
  if (with_removed_box) s.add_object(box("floor_box", kRemovedBoxSize, kRemovedBoxCenter));
  if (with_added) s.add_object(box("added_box", kAddedBoxSize, kAddedBoxCenter));
  return s;
}

inline CameraIntrinsics small_kinect() {
  return CameraIntrinsics{}.scaled(0.25);
}  // 160 x 120

// An optical frame at `position` looking at `target` (image y toward the floor).
inline Isometry3 look_at(const Vec3& position, const Vec3& target) {
  const Vec3 z = (target - position).normalized();
  const Vec3 down = (Vec3(0, 0, -1) - Vec3(0, 0, -1).dot(z) * z).normalized();
  Isometry3 T = Isometry3::Identity();
  T.linear().col(0) = down.cross(z);
  T.linear().col(1) = down;
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

// Camera poses at `eyes`, looking out and down at yaws within [yaw_lo, yaw_hi].
inline std::vector<Isometry3> survey_poses(const std::vector<Vec3>& eyes, double yaw_lo,
                                           double yaw_hi, int n) {
  std::vector<Isometry3> poses;
  for (const Vec3& eye : eyes)
    for (int i = 0; i < n; ++i) {
      const double yaw = yaw_lo + (yaw_hi - yaw_lo) * (i + 0.5) / n;
      for (double down : {0.35, 1.0, 3.0}) {
        const Vec3 dir(std::cos(yaw), std::sin(yaw), -down);
        poses.push_back(look_at(eye, eye + dir));
      }
    }
  return poses;
}
inline const Vec3 kSurveyEye(-0.2, -0.3, 1.4);
// Eyes from which the whole room is seen (the test views look from the free space they carve).
inline std::vector<Vec3> room_eyes() {
  return {kSurveyEye,           Vec3(-0.6, -0.6, 1.4), Vec3(0.6, -0.6, 1.4),
          Vec3(-0.6, 0.6, 1.5), Vec3(0.6, 0.7, 1.5),   Vec3(0.0, -0.5, 1.3)};
}

inline DepthFrame render(const sim::Scene& scene, const Isometry3& T_W_C, bool noise = false,
                         std::uint64_t seed = 1,
                         const CameraIntrinsics& intrinsics = small_kinect()) {
  sim::NoiseConfig n;
  n.enabled = noise;
  const sim::DepthCamera camera(scene, intrinsics, n);
  DepthFrame f;
  camera.render(T_W_C, f, seed);
  return f;
}

inline mapping::MapConfig grid_config() {
  mapping::MapConfig c;
  c.voxel_size_m = 0.04;
  c.truncation_voxels = 2;
  c.bounds_m = {Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 2.0)};
  c.threads = 2;
  return c;
}

// The background map of `scene` seen from `eyes` (yaw range as survey_poses).
inline std::shared_ptr<const BackgroundModel> background_of(
    const sim::Scene& scene, const std::vector<Vec3>& eyes = room_eyes(), double yaw_lo = -M_PI,
    double yaw_hi = M_PI, int n = 12) {
  mapping::TsdfMap map(grid_config());
  map.carve_free(mapping::FreeRegion::cube(kSurveyEye, 0.4));
  for (const Isometry3& T : survey_poses(eyes, yaw_lo, yaw_hi, n)) map.integrate(render(scene, T));
  return std::make_shared<const BackgroundModel>(map.snapshot());
}

// Where the test frames look from: the table (and the added box), the floor box.
inline Isometry3 table_view() {
  return look_at(Vec3(-0.55, -0.6, 1.35), Vec3(0.3, 0.3, 0.75));
}
inline Isometry3 floor_view() {
  return look_at(Vec3(0.0, -0.5, 1.3), Vec3(-0.5, 0.45, 0.15));
}

}  // namespace vantage::object_modeling::testing
