// Depth frames of a scene from a sweep around the room's middle, for the benchmarks that need a
// recorded map: the simulated Kinect (640 x 480) at the start pose's height, yaw stepping round
// the room, pitch alternating between 0.1 rad and `pitch_down_rad` below the horizon, on a 0.2 m
// circle (so every frame sees the walls beyond the camera's 0.5 m minimum range). `phase` shifts
// the yaw steps (0.5: half a step, a second sweep between the first one's frames).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/common/geometry.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::perf {

inline std::vector<DepthFrame> sweep_frames(const sim::Scene& scene, int count,
                                            double pitch_down_rad, double phase = 0.0) {
  const sim::DepthCamera camera(scene);
  const Vec3 start(scene.bounds.center_m().x(), scene.bounds.center_m().y(),
                   scene.start_pose.translation().z());
  const Vec3 rpy0 = rpy_from_rotation(scene.start_pose.linear());
  std::vector<DepthFrame> frames(count);
  for (int i = 0; i < count; ++i) {
    const double yaw = rpy0.z() + 2.0 * M_PI * (i + phase) / count;
    const double pitch = (i % 2 ? pitch_down_rad : 0.1);
    const Vec3 p = start + Vec3(0.2 * std::cos(yaw), 0.2 * std::sin(yaw), 0.1 * std::sin(3.0 * i));
    camera.render(optical_from_body(make_pose(p, Vec3(0.0, pitch, yaw))), frames[i]);
    frames[i].stamp_s = 0.1 * i;
    frames[i].sequence = static_cast<std::uint64_t>(i);
  }
  return frames;
}

}  // namespace vantage::perf
