#include "vantage/sim/depth_camera.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "vantage/common/pinhole_tiles.hpp"

namespace vantage::sim {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Uniform in (0, 1), never 0.
double unit_open(std::uint64_t bits) {
  return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;
}

}  // namespace

double gaussian_from_counter(std::uint64_t seed, std::uint64_t index) {
  const std::uint64_t a = splitmix64(seed ^ splitmix64(index));
  const std::uint64_t b = splitmix64(a);
  const double u1 = unit_open(a), u2 = unit_open(b);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

DepthCamera::DepthCamera(const Scene& scene, CameraIntrinsics intrinsics, NoiseConfig noise)
    : intrinsics_(intrinsics),
      noise_(noise),
      caster_(scene.triangles()),
      triangle_object_(scene.triangle_object()) {
  intrinsics_.validate();
  for (const SceneObject& o : scene.objects) {
    const Vec3 c = (o.color.cwiseMax(0.0).cwiseMin(1.0) * 255.0);
    object_color_.push_back(
        {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())});
    object_returns_depth_.push_back(o.returns_depth ? 1 : 0);
  }
}

void DepthCamera::render(const Isometry3& T_W_C, DepthFrame& out, std::uint64_t noise_seed) const {
  render_impl(T_W_C, nullptr, out, noise_seed);
}

void DepthCamera::render(const Isometry3& T_W_C, const RayCaster& robot, ImageHits& robot_hits,
                         DepthFrame& out, std::uint64_t noise_seed) const {
  robot.render(T_W_C, intrinsics_, 1.0e4, robot_hits, /*parallel=*/true);
  render_impl(T_W_C, &robot_hits, out, noise_seed);
}

void DepthCamera::render_impl(const Isometry3& T_W_C, const ImageHits* robot_hits, DepthFrame& out,
                              std::uint64_t noise_seed) const {
  const std::size_t n = intrinsics_.pixel_count();
  out.intrinsics = intrinsics_;
  out.T_W_C = T_W_C;
  if (out.depth_m.size() != n) out.depth_m.resize(n);
  if (out.color.size() != n) out.color.resize(n);
  if (out.object_id.size() != n) out.object_id.resize(n);
  const float min_z = static_cast<float>(intrinsics_.min_range_m);
  const float max_z = static_cast<float>(intrinsics_.max_range_m);
  // Color and object id show what is hit up to this far (beyond the sensor range, e.g. a far
  // wall, still renders in color); depth is cut to the range.
  constexpr float kFarZ = 1.0e4f;
  const bool noisy = noise_.enabled;
  // Raw pointers: the per-pixel body must not reload vector internals through `out`.
  float* const depth = out.depth_m.data();
  std::array<std::uint8_t, 3>* const color = out.color.data();
  std::int32_t* const ids = out.object_id.data();
  const std::int32_t* const triangle_object = triangle_object_.data();
  const std::array<float, 3>* const object_color = object_color_.data();
  const std::uint8_t* const returns_depth = object_returns_depth_.data();
  const float* const robot_z = robot_hits != nullptr ? robot_hits->z_m.data() : nullptr;
  const std::uint32_t* const robot_primitive =
      robot_hits != nullptr ? robot_hits->primitive.data() : nullptr;
  vantage::detail::for_each_pixel_hit(
      caster_, T_W_C, intrinsics_, kFarZ, /*parallel=*/true,
      [=, this](std::size_t index, float z, std::uint32_t primitive, float nx, float ny, float nz,
                float dx, float dy, float dz) {
        if (robot_z != nullptr && robot_primitive[index] != kNoHit &&
            (primitive == kNoHit || robot_z[index] < z)) {
          // The robot is in front: a mid-grey surface, no shading needed to tell it apart.
          const float zr = robot_z[index];
          ids[index] = kRobotObjectId;
          color[index] = {128, 128, 128};
          float d = zr;
          if (noisy) {
            d += static_cast<float>(noise_.sigma_m(zr) * gaussian_from_counter(noise_seed, index));
          }
          depth[index] = zr >= min_z && zr <= max_z && d > 0.0f ? d : 0.0f;
          return;
        }
        if (primitive == kNoHit) {
          depth[index] = 0.0f;
          color[index] = {0, 0, 0};
          ids[index] = -1;
          return;
        }
        const std::int32_t object = triangle_object[primitive];
        ids[index] = object;
        // Lambert shading with a headlight: |cos| between the view ray and the normal.
        const float nd = nx * dx + ny * dy + nz * dz;
        const float norms = (nx * nx + ny * ny + nz * nz) * (dx * dx + dy * dy + dz * dz);
        const float cosine = norms > 0.0f ? std::abs(nd) / std::sqrt(norms) : 1.0f;
        const float shade = 0.35f + 0.65f * cosine;
        const std::array<float, 3>& c = object_color[object];
        color[index] = {static_cast<std::uint8_t>(c[0] * shade + 0.5f),
                        static_cast<std::uint8_t>(c[1] * shade + 0.5f),
                        static_cast<std::uint8_t>(c[2] * shade + 0.5f)};
        float d = z;
        if (noisy) {
          d += static_cast<float>(noise_.sigma_m(z) * gaussian_from_counter(noise_seed, index));
        }
        const bool reading = returns_depth[object] && z >= min_z && z <= max_z && d > 0.0f;
        depth[index] = reading ? d : 0.0f;
      });
}

}  // namespace vantage::sim
