// Private: the tiled pinhole ray loop shared by RayCaster::render and DepthCamera::render.
#pragma once

#include <embree3/rtcore.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>

#include "vantage/common/camera.hpp"
#include "vantage/common/ray_caster.hpp"

namespace vantage::detail {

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
    // Fields that Embree does not modify: set once.
    for (int i = 0; i < 16; ++i) {
      rh.ray.org_x[i] = o.x();
      rh.ray.org_y[i] = o.y();
      rh.ray.org_z[i] = o.z();
      rh.ray.tnear[i] = 0.0f;
      rh.ray.time[i] = 0.0f;
      rh.ray.mask[i] = 0xFFFFFFFFu;
      rh.ray.id[i] = static_cast<unsigned>(i);
      rh.ray.flags[i] = 0;
    }
    for (int ty = ty0; ty < ty1; ++ty) {
      const int v0 = ty * kTile;
      float yc[kTile];
      for (int r = 0; r < kTile; ++r) yc[r] = (static_cast<float>(v0 + r) - cy) * fy_inv;
      for (int tx = tx0; tx < tx1; ++tx) {
        const int u0 = tx * kTile;
        float xc[kTile];
        for (int c = 0; c < kTile; ++c) xc[c] = (static_cast<float>(u0 + c) - cx) * fx_inv;
        const bool full = u0 + kTile <= W && v0 + kTile <= H;
        for (int i = 0; i < 16; ++i) {
          const float x = xc[i & 3], y = yc[i >> 2];
          valid[i] = (full || (u0 + (i & 3) < W && v0 + (i >> 2) < H)) ? -1 : 0;
          rh.ray.dir_x[i] = R(0, 0) * x + R(0, 1) * y + R(0, 2);
          rh.ray.dir_y[i] = R(1, 0) * x + R(1, 1) * y + R(1, 2);
          rh.ray.dir_z[i] = R(2, 0) * x + R(2, 1) * y + R(2, 2);
          rh.ray.tfar[i] = max_z;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene, &context, &rh);
        for (int i = 0; i < 16; ++i) {
          if (!valid[i]) continue;
          const std::size_t index = static_cast<std::size_t>(v0 + (i >> 2)) * W + u0 + (i & 3);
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

}  // namespace vantage::detail
