// The simulated Kinect-like depth camera: Embree ray casting of a scene's meshes.
//
// Per pixel: z-depth in metres along the optical axis (0 = no reading), linear RGB color
// (Lambert-shaded object color, black on a miss) and the object id (index into
// Scene::objects, -1 on a miss). No reading when the first hit is closer than min_range_m or
// farther than max_range_m, or belongs to an object with returns_depth = false (paper §8); color
// and object id still show what the ray hit. Optional Gaussian depth noise with
// sigma_z(z) = sigma_base_m + sigma_quadratic_per_m2 * (z - sigma_offset_m)^2, drawn from a
// counter-based generator keyed by (seed, pixel): the same seed gives the same frame whatever
// the thread count.
//
// Thread safety: render() is const and may run concurrently; it parallelizes over tiles itself
// with TBB (inside the caller's task_arena, so an arena of concurrency 1 makes it serial).
#pragma once

#include <cstdint>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/common/geometry.hpp"
#include "vantage/common/ray_caster.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::sim {

// The model (vantage::DepthNoiseModel) and whether the camera draws from it.
struct NoiseConfig : DepthNoiseModel {
  bool enabled = false;
};

// DepthFrame::object_id of a pixel that shows the robot itself.
inline constexpr std::int32_t kRobotObjectId = -2;

class DepthCamera {
 public:
  // Builds the Embree scene from scene.triangles() (copies what it needs; the scene may go
  // away). Throws std::invalid_argument when the intrinsics are invalid.
  DepthCamera(const Scene& scene, CameraIntrinsics intrinsics = {}, NoiseConfig noise = {});

  // Renders from the optical pose T_W_C (optical frame -> world). Fills out.intrinsics,
  // out.T_W_C, depth_m, color and object_id, reusing out's buffers (no allocation once they
  // have the right size); leaves stamp_s and sequence to the caller. noise_seed selects the
  // noise draw when noise is enabled.
  void render(const Isometry3& T_W_C, DepthFrame& out, std::uint64_t noise_seed = 0) const;
  // The same with the robot's own geometry in view: `robot` holds its link meshes in the world
  // frame at the pose of the frame; where it is hit before the scene, the pixel shows the robot
  // (kRobotObjectId, robot_color, its depth under the same noise and range). robot_hits is
  // scratch (no allocation once sized).
  void render(const Isometry3& T_W_C, const RayCaster& robot, ImageHits& robot_hits,
              DepthFrame& out, std::uint64_t noise_seed = 0) const;

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const NoiseConfig& noise() const { return noise_; }
  const RayCaster& ray_caster() const { return caster_; }

 private:
  CameraIntrinsics intrinsics_;
  NoiseConfig noise_;
  RayCaster caster_;
  std::vector<std::int32_t> triangle_object_;
  std::vector<std::array<float, 3>> object_color_;  // 0..255 scale
  std::vector<std::uint8_t> object_returns_depth_;

  void render_impl(const Isometry3& T_W_C, const ImageHits* robot_hits, DepthFrame& out,
                   std::uint64_t noise_seed) const;
};

// A standard normal deviate from (seed, index): counter-based (SplitMix64 + Box-Muller),
// deterministic and independent of evaluation order. Exposed for tests.
double gaussian_from_counter(std::uint64_t seed, std::uint64_t index);

}  // namespace vantage::sim
