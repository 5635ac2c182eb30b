// A reduced mapping run for unit tests that need a map growing frame by frame: SIMENV1 at 5 cm,
// a 160 x 120 camera, the start pose's initial carve, and the camera turning and drifting
// through the room (frame i: yaw 0.45 i about the start pose, sideways 0.3 sin(0.4 i), forward
// 0.04 i). Header-only; uses the sim and mapping libraries of the test that includes it.
#pragma once

#include <cmath>
#include <string>

#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::testing {

class RoomWalk {
 public:
  explicit RoomWalk(const std::string& source_dir)
      : scene_(sim::load_scene(source_dir + "/config/scenes/simenv1.yaml")),
        camera_(CameraIntrinsics{}.scaled(0.25)),
        map_(map_config(scene_)),
        sensor_(scene_, camera_) {
    map_.carve_free(mapping::FreeRegion::cube(scene_.start_pose.translation(), 0.4));
  }

  // Renders and integrates frame i; returns the map's snapshot after it.
  mapping::MapSnapshot step(int i) {
    Isometry3 T_W_B = scene_.start_pose;
    T_W_B.linear() = Eigen::AngleAxisd(0.45 * i, Vec3::UnitZ()).toRotationMatrix() * T_W_B.linear();
    T_W_B.translation() += Vec3(0.3 * std::sin(0.4 * i), 0.04 * i, 0.0);
    sensor_.render(optical_from_body(T_W_B), frame_);
    map_.integrate(frame_);
    return map_.snapshot();
  }

  const sim::Scene& scene() const { return scene_; }
  const CameraIntrinsics& camera() const { return camera_; }

 private:
  static mapping::MapConfig map_config(const sim::Scene& scene) {
    mapping::MapConfig mc;
    mc.voxel_size_m = 0.05;
    mc.truncation_voxels = 2;
    mc.bounds_m = scene.bounds;
    return mc;
  }

  sim::Scene scene_;
  CameraIntrinsics camera_;
  mapping::TsdfMap map_;
  sim::DepthCamera sensor_;
  DepthFrame frame_;
};

}  // namespace vantage::testing
