// Analytic depth frames for the mapping tests: scenes as ray-hit functions, rendered exactly.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "vantage/common/camera.hpp"
#include "vantage/common/geometry.hpp"
#include "vantage/mapping/tsdf_map.hpp"

namespace vantage::mapping::testing {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Ray o + t d (d not necessarily unit) -> smallest t > 0 of a hit, or kNoHit.
using Scene = std::function<double(const Vec3& o, const Vec3& d)>;

inline double hit_plane(const Vec3& o, const Vec3& d, int axis, double value) {
  if (d[axis] == 0.0) return kNoHit;
  const double t = (value - o[axis]) / d[axis];
  return t > 0.0 ? t : kNoHit;
}

// Entry into a solid box seen from outside.
inline double hit_box_outside(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi) {
  double t0 = 0.0, t1 = kNoHit;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return kNoHit;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return (t0 <= t1 && t0 > 0.0) ? t0 : kNoHit;
}

// Exit from a box seen from inside (the walls of a closed room).
inline double hit_box_inside(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi) {
  double t = kNoHit;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0) t = std::min(t, (hi[a] - o[a]) / d[a]);
    if (d[a] < 0.0) t = std::min(t, (lo[a] - o[a]) / d[a]);
  }
  return t;
}

inline Isometry3 pose_looking(const Vec3& position, const Vec3& forward) {
  Isometry3 T = Isometry3::Identity();
  const Vec3 z = forward.normalized();
  Vec3 helper = std::abs(z.z()) < 0.9 ? Vec3(0, 0, -1) : Vec3(0, -1, 0);  // image "down"
  Vec3 y = (helper - helper.dot(z) * z).normalized();
  Vec3 x = y.cross(z);
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

// z-depth image of `scene` (0 where nothing is hit or out of range).
inline DepthFrame render(const CameraIntrinsics& K, const Isometry3& T_W_C, const Scene& scene,
                         bool with_color = false) {
  DepthFrame f;
  f.intrinsics = K;
  f.T_W_C = T_W_C;
  f.depth_m.assign(K.pixel_count(), 0.0f);
  if (with_color) f.color.assign(K.pixel_count(), {200, 120, 40});
  const Vec3 o = T_W_C.translation();
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const Vec3 d_C((u - K.cx_px) / K.fx_px, (v - K.cy_px) / K.fy_px, 1.0);
      const double t = scene(o, T_W_C.linear() * d_C);  // parameter = z-depth since d_C.z = 1
      if (t >= K.min_range_m && t <= K.max_range_m)
        f.depth_m[static_cast<std::size_t>(v) * K.width_px + u] = static_cast<float>(t);
    }
  return f;
}

// Small camera with the given horizontal field of view (degrees).
inline CameraIntrinsics small_camera(int width, int height, double hfov_deg, double min_m = 0.1,
                                     double max_m = 4.0) {
  CameraIntrinsics K;
  K.width_px = width;
  K.height_px = height;
  K.fx_px = K.fy_px = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  K.cx_px = 0.5 * width - 0.5;
  K.cy_px = 0.5 * height - 0.5;
  K.min_range_m = min_m;
  K.max_range_m = max_m;
  return K;
}

// The shipped configs' resolution for thin objects: 2 cm voxels, a 2-voxel band, two threads.
inline MapConfig thin_object_config(const Aabb& bounds, bool unmeasured_surfaces_are_frontier) {
  MapConfig c;
  c.voxel_size_m = 0.02;
  c.truncation_voxels = 2;
  c.unmeasured_surfaces_are_frontier = unmeasured_surfaces_are_frontier;
  c.bounds_m = bounds;
  c.threads = 2;
  return c;
}

// A 4 cm x 4 cm x 0.7 m table leg standing at the origin, a floor and walls at x, y = -1.4:
// integrated from one view of its +x face and one of its +y face (its -x and -y faces are never
// hit, but rays passing beside them carve the space in front of them). Bounds +-1.5 m. False
// when a frame was rejected.
inline bool integrate_leg_seen_from_two_sides(TsdfMap& map) {
  const Vec3 leg_lo(-0.02, -0.02, 0.0), leg_hi(0.02, 0.02, 0.7);
  const auto scene = [&](const Vec3& o, const Vec3& d) {
    return std::min({hit_box_outside(o, d, leg_lo, leg_hi), hit_plane(o, d, 2, 0.0),
                     hit_plane(o, d, 0, -1.4), hit_plane(o, d, 1, -1.4)});
  };
  const CameraIntrinsics K = small_camera(160, 120, 60.0, 0.1, 4.0);
  return map.integrate(render(K, pose_looking(Vec3(1.0, 0, 0.35), -Vec3::UnitX()), scene)).ok() &&
         map.integrate(render(K, pose_looking(Vec3(0, 1.0, 0.35), -Vec3::UnitY()), scene)).ok();
}
inline const Aabb kLegSceneBounds{Vec3(-1.5, -1.5, -0.1), Vec3(1.5, 1.5, 1.5)};

}  // namespace vantage::mapping::testing
