// Private: the tiled pinhole ray loop shared by RayCaster::render and DepthCamera::render.
#pragma once

#include <embree3/rtcore.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>

#include "vantage/common/camera.hpp"
#include "vantage/sim/ray_caster.hpp"

namespace vantage::sim::detail {

inline constexpr int kTile = 4;  // 4 x 4 pixels = one 16-ray packet

// Calls f(pixel_index, z_m, primitive, ng_x, ng_y, ng_z, dir_x, dir_y, dir_z) for every pixel,
// where z_m is the z-depth of the first hit (the ray direction has optical z = 1, so the ray
// parameter is the z-depth), primitive kNoHit on a miss, ng the unnormalized geometric normal
// and dir the world ray direction (optical z = 1). Rays run from z = 0 to z = max_z. f may be
// called concurrently for distinct pixels when `parallel`.
template <class F>
void for_each_pixel_hit(const RayCaster& caster, const Isometry3& T_W_C, const CameraIntrinsics& K,
                        float max_z, bool parallel, F&& f) {
  const Eigen::Matrix3f R = T_W_C.linear().cast<float>();
  const Eigen::Vector3f o = T_W_C.translation().cast<float>();
  const float fx_inv = static_cast<float>(1.0 / K.fx_px),
              fy_inv = static_cast<float>(1.0 / K.fy_px);
  const float cx = static_cast<float>(K.cx_px), cy = static_cast<float>(K.cy_px);
  const int W = K.width_px, H = K.height_px;
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  auto scene = static_cast<RTCScene>(caster.embree_scene());

  auto run = [&](int ty0, int ty1, int tx0, int tx1) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (int ty = ty0; ty < ty1; ++ty) {
      for (int tx = tx0; tx < tx1; ++tx) {
        for (int i = 0; i < 16; ++i) {
          const int u = tx * kTile + (i & 3), v = ty * kTile + (i >> 2);
          valid[i] = (u < W && v < H) ? -1 : 0;
          const float xc = (static_cast<float>(u) - cx) * fx_inv;
          const float yc = (static_cast<float>(v) - cy) * fy_inv;
          rh.ray.org_x[i] = o.x();
          rh.ray.org_y[i] = o.y();
          rh.ray.org_z[i] = o.z();
          rh.ray.dir_x[i] = R(0, 0) * xc + R(0, 1) * yc + R(0, 2);
          rh.ray.dir_y[i] = R(1, 0) * xc + R(1, 1) * yc + R(1, 2);
          rh.ray.dir_z[i] = R(2, 0) * xc + R(2, 1) * yc + R(2, 2);
          rh.ray.tnear[i] = 0.0f;
          rh.ray.tfar[i] = max_z;
          rh.ray.time[i] = 0.0f;
          rh.ray.mask[i] = 0xFFFFFFFFu;
          rh.ray.id[i] = static_cast<unsigned>(i);
          rh.ray.flags[i] = 0;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene, &context, &rh);
        for (int i = 0; i < 16; ++i) {
          if (!valid[i]) continue;
          const int u = tx * kTile + (i & 3), v = ty * kTile + (i >> 2);
          const std::size_t index = static_cast<std::size_t>(v) * W + u;
          const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
          f(index, rh.ray.tfar[i], hit ? rh.hit.primID[i] : kNoHit, rh.hit.Ng_x[i], rh.hit.Ng_y[i],
            rh.hit.Ng_z[i], rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]);
        }
      }
    }
  };
  if (parallel && tiles_x * tiles_y > 32) {
    tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 4, 0, tiles_x, 8),
                      [&](const tbb::blocked_range2d<int>& r) {
                        run(r.rows().begin(), r.rows().end(), r.cols().begin(), r.cols().end());
                      });
  } else {
    run(0, tiles_y, 0, tiles_x);
  }
}

}  // namespace vantage::sim::detail
