#include "vantage/mapping/tsdf_map.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vantage::mapping {

namespace {
constexpr int kTilePx = 16;
}  // namespace

std::string_view to_string(IntegrationStatus status) {
  switch (status) {
    case IntegrationStatus::kOk:
      return "ok";
    case IntegrationStatus::kInvalidPose:
      return "frame rejected: T_W_C is not a valid rigid transform (NaN/inf, or a rotation that "
             "is not orthonormal, e.g. from a non-unit quaternion)";
    case IntegrationStatus::kInvalidDepthImage:
      return "frame rejected: depth image size does not match the intrinsics (width * height), "
             "or the intrinsics are invalid";
  }
  return "unknown integration status";
}

struct TsdfMap::Scratch {
  std::vector<float> depth;     // cleaned depth, 0 = no reading
  std::vector<float> tile_max;  // max valid depth per kTilePx tile, 0 = no reading
  int tiles_x = 0;
  int tiles_y = 0;
  struct Candidate {
    BlockIndex index;
    TsdfLayer::Entry* entry = nullptr;
    std::shared_ptr<TsdfBlock> fresh;  // a new block (allocated or copied) when changed
    bool changed = false;
  };
  std::vector<Candidate> candidates;
};

TsdfMap::TsdfMap(const MapConfig& config) : config_(config), scratch_(std::make_unique<Scratch>()) {
  config_.validate();
  block_range(config_, min_block_, max_block_);
  arena_ = config_.threads > 0 ? std::make_unique<tbb::task_arena>(config_.threads)
                               : std::make_unique<tbb::task_arena>();
}

TsdfMap::~TsdfMap() = default;

TsdfBlock* TsdfMap::writable_block(TsdfLayer::Entry& entry) {
  if (entry.epoch <= shared_epoch_) {
    entry.block = std::make_shared<TsdfBlock>(*entry.block);
    entry.epoch = epoch_;
  }
  // The block was allocated by this map (make_shared<TsdfBlock>) in an epoch that no snapshot
  // has seen, so no other thread can reach it: changing it in place is safe.
  return const_cast<TsdfBlock*>(entry.block.get());
}

void TsdfMap::carve_free(const FreeRegion& region) {
  if (region.empty()) return;
  MapSnapshot geometry(config_, std::make_shared<TsdfLayer>(), {}, 0, 0.0);
  const float trunc = config_.truncation_m();
  auto carve_box = [&](const Vec3& lo_m, const Vec3& hi_m) {
    const VoxelIndex lo = geometry.voxel_index(lo_m);
    const VoxelIndex hi = geometry.voxel_index(hi_m);
    const BlockIndex blo = block_of_voxel(lo);
    const BlockIndex bhi = block_of_voxel(hi);
    for (std::int32_t bz = std::max(blo.z, min_block_.z); bz <= std::min(bhi.z, max_block_.z); ++bz)
      for (std::int32_t by = std::max(blo.y, min_block_.y); by <= std::min(bhi.y, max_block_.y);
           ++by)
        for (std::int32_t bx = std::max(blo.x, min_block_.x); bx <= std::min(bhi.x, max_block_.x);
             ++bx) {
          const BlockIndex b{bx, by, bz};
          TsdfLayer::Entry* entry = layer_.find(b);
          if (!entry) {
            auto fresh = std::make_shared<TsdfBlock>();
            fresh->index = b;
            entry = &layer_.put(std::move(fresh));
            entry->epoch = epoch_;
          }
          TsdfBlock* blk = writable_block(*entry);
          bool changed = false;
          for (int lz = 0; lz < kBlockSide; ++lz)
            for (int ly = 0; ly < kBlockSide; ++ly)
              for (int lx = 0; lx < kBlockSide; ++lx) {
                const VoxelIndex v{bx * 8 + lx, by * 8 + ly, bz * 8 + lz};
                if (!geometry.voxel_in_bounds(v) || !region.contains(geometry.voxel_center(v)))
                  continue;
                TsdfVoxel& vox = blk->at(lx, ly, lz);
                vox.sdf_m = trunc;
                vox.weight = std::max(vox.weight, 1.0f);
                changed = true;
              }
          if (changed) {
            entry->modified_count = integration_count_;
            entry->dirty = kAllConsumers;
            changed_since_snapshot_ = true;
          }
        }
  };
  for (const Aabb& box : region.boxes) carve_box(box.min_m, box.max_m);
  for (const Sphere& s : region.spheres)
    carve_box(s.center_m - Vec3::Constant(s.radius_m), s.center_m + Vec3::Constant(s.radius_m));
  carve_.boxes.insert(carve_.boxes.end(), region.boxes.begin(), region.boxes.end());
  carve_.spheres.insert(carve_.spheres.end(), region.spheres.begin(), region.spheres.end());
}

namespace {

struct FrameParams {
  Eigen::Matrix3f R_C_W;
  Eigen::Vector3f t_C_W;
  float fx, fy, cx, cy;
  int width, height;
  float trunc;
  float max_weight;
  float voxel_size;
  float free_snap;  // new sdf within this of the truncation snaps to free
  const float* depth;
  const std::array<std::uint8_t, 3>* color;  // null when not integrating color
};

// Updates the 512 voxels of `blk` (block index b) from the frame; returns whether any changed.
template <bool kColor>
bool integrate_block(const FrameParams& P, const BlockIndex& b, TsdfBlock& blk) {
  const float vs = P.voxel_size;
  const Eigen::Vector3f p_W0((b.x * 8 + 0.5f) * vs, (b.y * 8 + 0.5f) * vs, (b.z * 8 + 0.5f) * vs);
  const Eigen::Vector3f p_C0 = P.R_C_W * p_W0 + P.t_C_W;
  const Eigen::Vector3f sx = P.R_C_W.col(0) * vs;
  const Eigen::Vector3f sy = P.R_C_W.col(1) * vs;
  const Eigen::Vector3f sz = P.R_C_W.col(2) * vs;
  const float u_hi = static_cast<float>(P.width) - 0.5f;
  const float v_hi = static_cast<float>(P.height) - 0.5f;
  const float trunc = P.trunc;
  const float max_w = P.max_weight;
  bool changed = false;
  TsdfVoxel* vox = blk.voxels.data();
  for (int lz = 0; lz < kBlockSide; ++lz) {
    for (int ly = 0; ly < kBlockSide; ++ly) {
      const Eigen::Vector3f row = p_C0 + static_cast<float>(ly) * sy + static_cast<float>(lz) * sz;
      for (int lx = 0; lx < kBlockSide; ++lx, ++vox) {
        const float px = row.x() + static_cast<float>(lx) * sx.x();
        const float py = row.y() + static_cast<float>(lx) * sx.y();
        const float pz = row.z() + static_cast<float>(lx) * sx.z();
        if (pz < 1e-3f) continue;
        const float inv_z = 1.0f / pz;
        const float u = P.fx * px * inv_z + P.cx;
        const float v = P.fy * py * inv_z + P.cy;
        if (!(u >= -0.5f && u < u_hi && v >= -0.5f && v < v_hi)) continue;
        const int pix = static_cast<int>(v + 0.5f) * P.width + static_cast<int>(u + 0.5f);
        const float d = P.depth[pix];
        if (d == 0.0f) continue;
        const float sdf = std::abs(d) - pz;
        if (sdf < -trunc) continue;
        const float w = vox->weight;
        if (sdf >= trunc) {
          // Free observation.
          if (w <= 0.0f) {
            vox->sdf_m = trunc;
            vox->weight = 1.0f;
            changed = true;
          } else if (vox->sdf_m >= trunc) {
            if (w < max_w) {
              vox->weight = std::min(w + 1.0f, max_w);
              changed = true;
            }
          } else {
            float s = (vox->sdf_m * w + trunc) / (w + 1.0f);
            if (s >= trunc - P.free_snap) s = trunc;
            vox->sdf_m = s;
            vox->weight = std::min(w + 1.0f, max_w);
            changed = true;
          }
        } else if (d > 0.0f) {
          // Band observation (not of a free-only reading, stored negated).
          if (sdf > 0.0f) vox->flags |= kVoxelFrontBand;
          vox->sdf_m = (vox->sdf_m * w + sdf) / (w + 1.0f);
          vox->weight = std::min(w + 1.0f, max_w);
          if constexpr (kColor) {
            const std::array<std::uint8_t, 3>& c = P.color[pix];
            const float cw = (vox->flags & kVoxelHasColor) ? std::min(w, max_w) : 0.0f;
            for (int k = 0; k < 3; ++k)
              vox->color[k] =
                  static_cast<std::uint8_t>((vox->color[k] * cw + c[k]) / (cw + 1.0f) + 0.5f);
            vox->flags |= kVoxelHasColor;
          }
          changed = true;
        }
      }
    }
  }
  return changed;
}

}  // namespace

IntegrationResult TsdfMap::integrate(const DepthFrame& frame) {
  return integrate(frame, {});
}

IntegrationResult TsdfMap::integrate(const DepthFrame& frame, const IntegrationLimits& limits) {
  IntegrationResult result;
  if (!is_valid_pose(frame.T_W_C)) {
    result.status = IntegrationStatus::kInvalidPose;
    return result;
  }
  const CameraIntrinsics& K = frame.intrinsics;
  if (K.width_px <= 0 || K.height_px <= 0 || !(K.fx_px > 0.0) || !(K.fy_px > 0.0) ||
      !std::isfinite(K.cx_px) || !std::isfinite(K.cy_px) ||
      frame.depth_m.size() != K.pixel_count() ||
      (!limits.free_only.empty() && limits.free_only.size() != K.pixel_count())) {
    result.status = IntegrationStatus::kInvalidDepthImage;
    return result;
  }
  Scratch& S = *scratch_;
  const int W = K.width_px, H = K.height_px;
  // 1. Clean the depth image and build the tile maxima.
  S.depth.resize(K.pixel_count());
  S.tiles_x = (W + kTilePx - 1) / kTilePx;
  S.tiles_y = (H + kTilePx - 1) / kTilePx;
  S.tile_max.assign(static_cast<std::size_t>(S.tiles_x) * S.tiles_y, 0.0f);
  const float min_d = static_cast<float>(K.min_range_m);
  const float max_d = static_cast<float>(std::min(K.max_range_m, config_.max_integration_range_m));
  float frame_max = 0.0f;
  std::size_t valid = 0;
  for (int v = 0; v < H; ++v) {
    float* tile_row = &S.tile_max[static_cast<std::size_t>(v / kTilePx) * S.tiles_x];
    const float* in = &frame.depth_m[static_cast<std::size_t>(v) * W];
    float* out = &S.depth[static_cast<std::size_t>(v) * W];
    // Free-only readings are stored negated (integrate_block).
    const std::uint8_t* free_only =
        limits.free_only.empty() ? nullptr : &limits.free_only[static_cast<std::size_t>(v) * W];
    for (int u = 0; u < W; ++u) {
      const float d = in[u];
      const bool ok = d >= min_d && d <= max_d;  // false for NaN; inf exceeds max_d
      out[u] = ok ? (free_only && free_only[u] ? -d : d) : 0.0f;
      if (ok) {
        ++valid;
        float& t = tile_row[u / kTilePx];
        t = std::max(t, d);
      }
    }
  }
  for (float t : S.tile_max) frame_max = std::max(frame_max, t);
  result.valid_pixels = valid;
  ++integration_count_;
  last_stamp_s_ = frame.stamp_s;
  if (valid == 0) return result;

  FrameParams P;
  const Isometry3 T_C_W = frame.T_W_C.inverse();
  P.R_C_W = T_C_W.linear().cast<float>();
  P.t_C_W = T_C_W.translation().cast<float>();
  P.fx = static_cast<float>(K.fx_px);
  P.fy = static_cast<float>(K.fy_px);
  P.cx = static_cast<float>(K.cx_px);
  P.cy = static_cast<float>(K.cy_px);
  P.width = W;
  P.height = H;
  P.trunc = config_.truncation_m();
  P.max_weight = static_cast<float>(config_.max_weight);
  P.voxel_size = static_cast<float>(config_.voxel_size_m);
  P.free_snap = 0.01f * P.voxel_size;
  P.depth = S.depth.data();
  const bool use_color = config_.integrate_color && frame.color.size() == K.pixel_count();
  P.color = use_color ? frame.color.data() : nullptr;

  // 2. Candidate blocks: the frustum's world AABB, then a sphere-vs-frustum-planes test.
  const double bs = config_.block_size_m();
  const double z_far = frame_max + P.trunc;
  const double xl = (-0.5 - K.cx_px) / K.fx_px, xr = (W - 0.5 - K.cx_px) / K.fx_px;
  const double yt = (-0.5 - K.cy_px) / K.fy_px, yb = (H - 0.5 - K.cy_px) / K.fy_px;
  Vec3 lo = frame.T_W_C.translation(), hi = lo;
  for (double cxr : {xl, xr})
    for (double cyr : {yt, yb}) {
      const Vec3 p = frame.T_W_C * Vec3(cxr * z_far, cyr * z_far, z_far);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  auto to_block = [&](double x) { return static_cast<std::int32_t>(std::floor(x / bs)); };
  const BlockIndex blo{std::max(to_block(lo.x()), min_block_.x),
                       std::max(to_block(lo.y()), min_block_.y),
                       std::max(to_block(lo.z()), min_block_.z)};
  const BlockIndex bhi{std::min(to_block(hi.x()), max_block_.x),
                       std::min(to_block(hi.y()), max_block_.y),
                       std::min(to_block(hi.z()), max_block_.z)};
  const Vec3 n_left = Vec3(1, 0, -xl).normalized(), n_right = Vec3(-1, 0, xr).normalized();
  const Vec3 n_top = Vec3(0, 1, -yt).normalized(), n_bottom = Vec3(0, -1, yb).normalized();
  const double rb = 0.5 * std::sqrt(3.0) * bs;
  S.candidates.clear();
  auto consider = [&](const BlockIndex& b) {
    const Vec3 c_C = T_C_W * (Vec3(b.x + 0.5, b.y + 0.5, b.z + 0.5) * bs);
    if (c_C.z() < -rb || c_C.z() > z_far + rb || n_left.dot(c_C) < -rb || n_right.dot(c_C) < -rb ||
        n_top.dot(c_C) < -rb || n_bottom.dot(c_C) < -rb)
      return;
    Scratch::Candidate cand;
    cand.index = b;
    S.candidates.push_back(std::move(cand));
  };
  if (limits.blocks.empty()) {
    for (std::int32_t bz = blo.z; bz <= bhi.z; ++bz)
      for (std::int32_t by = blo.y; by <= bhi.y; ++by)
        for (std::int32_t bx = blo.x; bx <= bhi.x; ++bx) consider({bx, by, bz});
  } else {
    for (const BlockIndex& b : limits.blocks)
      if (b.x >= blo.x && b.y >= blo.y && b.z >= blo.z && b.x <= bhi.x && b.y <= bhi.y &&
          b.z <= bhi.z)
        consider(b);
  }
  for (Scratch::Candidate& c : S.candidates) c.entry = layer_.find(c.index);
  result.candidate_blocks = S.candidates.size();

  // 3. Integrate, in parallel over candidate blocks.
  const std::uint64_t shared_epoch = shared_epoch_;
  auto process = [&](Scratch::Candidate& cand) {
    // Cull by projecting the block's corners: outside the image, or behind every reading.
    const BlockIndex& b = cand.index;
    double zmin = std::numeric_limits<double>::infinity();
    double umin = zmin, vmin = zmin, umax = -zmin, vmax = -zmin;
    bool straddles = false;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p_C =
          T_C_W * (Vec3(b.x + (c & 1), b.y + ((c >> 1) & 1), b.z + ((c >> 2) & 1)) * bs);
      if (p_C.z() < 1e-3) {
        straddles = true;
        break;
      }
      zmin = std::min(zmin, p_C.z());
      const Eigen::Vector2d uv = K.project(p_C);
      umin = std::min(umin, uv.x());
      umax = std::max(umax, uv.x());
      vmin = std::min(vmin, uv.y());
      vmax = std::max(vmax, uv.y());
    }
    if (!straddles) {
      if (umax < -0.5 || vmax < -0.5 || umin >= W - 0.5 || vmin >= H - 0.5) return;
      const int tx0 =
          std::clamp(static_cast<int>(std::floor(umin + 0.5)) / kTilePx, 0, S.tiles_x - 1);
      const int tx1 =
          std::clamp(static_cast<int>(std::floor(umax + 0.5)) / kTilePx, 0, S.tiles_x - 1);
      const int ty0 =
          std::clamp(static_cast<int>(std::floor(vmin + 0.5)) / kTilePx, 0, S.tiles_y - 1);
      const int ty1 =
          std::clamp(static_cast<int>(std::floor(vmax + 0.5)) / kTilePx, 0, S.tiles_y - 1);
      float tmax = 0.0f;
      for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx)
          tmax = std::max(tmax, S.tile_max[static_cast<std::size_t>(ty) * S.tiles_x + tx]);
      if (tmax <= 0.0f || zmin > tmax + P.trunc) return;
    }
    const bool exclusive = cand.entry && cand.entry->epoch > shared_epoch;
    if (exclusive) {
      TsdfBlock& blk = *const_cast<TsdfBlock*>(cand.entry->block.get());
      cand.changed = P.color ? integrate_block<true>(P, b, blk) : integrate_block<false>(P, b, blk);
      return;
    }
    TsdfBlock local;
    if (cand.entry) {
      local = *cand.entry->block;
    } else {
      local.index = b;
    }
    cand.changed =
        P.color ? integrate_block<true>(P, b, local) : integrate_block<false>(P, b, local);
    if (cand.changed) cand.fresh = std::make_shared<TsdfBlock>(local);
  };
  arena_->execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, S.candidates.size(), 4),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) process(S.candidates[i]);
                      });
  });

  // 4. Commit: copied blocks first (entry pointers stay valid), then new blocks (put() may grow
  // the table and move entries); dirty bits and counters.
  for (Scratch::Candidate& cand : S.candidates) {
    if (!cand.changed || !cand.entry) continue;
    ++result.updated_blocks;
    if (cand.fresh) {
      ++result.copied_blocks;
      cand.entry->block = std::move(cand.fresh);
      cand.entry->epoch = epoch_;
    }
    cand.entry->modified_count = integration_count_;
    cand.entry->dirty = kAllConsumers;
  }
  for (Scratch::Candidate& cand : S.candidates) {
    if (!cand.changed || cand.entry) continue;
    ++result.updated_blocks;
    ++result.allocated_blocks;
    TsdfLayer::Entry& entry = layer_.put(std::move(cand.fresh));
    entry.epoch = epoch_;
    entry.modified_count = integration_count_;
    entry.dirty = kAllConsumers;
  }
  if (result.updated_blocks) changed_since_snapshot_ = true;
  return result;
}

MapSnapshot TsdfMap::snapshot() {
  if (changed_since_snapshot_ || !last_snapshot_layer_) {
    last_snapshot_layer_ = std::make_shared<const TsdfLayer>(layer_);
    shared_epoch_ = epoch_;
    ++epoch_;
    changed_since_snapshot_ = false;
  }
  return MapSnapshot(config_, last_snapshot_layer_, carve_, integration_count_, last_stamp_s_);
}

std::vector<BlockIndex> TsdfMap::take_dirty(MapConsumer consumer) {
  std::vector<BlockIndex> out;
  const std::uint8_t bit = consumer_bit(consumer);
  layer_.for_each_mutable([&](TsdfLayer::Entry& e) {
    if (e.dirty & bit) {
      out.push_back(e.index);
      e.dirty &= static_cast<std::uint8_t>(~bit);
    }
  });
  return out;
}

}  // namespace vantage::mapping
