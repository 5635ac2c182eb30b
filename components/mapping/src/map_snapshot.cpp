#include "vantage/mapping/map_snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh_common.hpp"

namespace vantage::mapping {

void block_range(const MapConfig& config, BlockIndex& min_block, BlockIndex& max_block) {
  const double vs = config.voxel_size_m;
  auto lo = [&](double x) {
    return floor_div(static_cast<std::int32_t>(std::floor(x / vs)), 8) - 1;
  };
  auto hi = [&](double x) {
    return floor_div(static_cast<std::int32_t>(std::floor(x / vs)), 8) + 1;
  };
  const Vec3& a = config.bounds_m.min_m;
  const Vec3& b = config.bounds_m.max_m;
  min_block = {lo(a.x()), lo(a.y()), lo(a.z())};
  max_block = {hi(b.x()), hi(b.y()), hi(b.z())};
}

void voxel_range_in_bounds(const MapConfig& config, VoxelIndex& min_voxel, VoxelIndex& max_voxel) {
  const double vs = config.voxel_size_m;
  auto lo = [&](double x) { return static_cast<std::int32_t>(std::ceil(x / vs - 0.5)); };
  auto hi = [&](double x) { return static_cast<std::int32_t>(std::floor(x / vs - 0.5)); };
  const Vec3& a = config.bounds_m.min_m;
  const Vec3& b = config.bounds_m.max_m;
  min_voxel = {lo(a.x()), lo(a.y()), lo(a.z())};
  max_voxel = {hi(b.x()), hi(b.y()), hi(b.z())};
}

MapSnapshot::MapSnapshot(MapConfig config, std::shared_ptr<const TsdfLayer> layer, FreeRegion carve,
                         std::uint64_t integration_count, double stamp_s)
    : config_(std::move(config)),
      layer_(std::move(layer)),
      carve_(std::move(carve)),
      integration_count_(integration_count),
      stamp_s_(stamp_s) {
  init_geometry();
}

void MapSnapshot::init_geometry() {
  block_range(config_, min_block_, max_block_);
  voxel_range_in_bounds(config_, min_voxel_in_bounds_, max_voxel_in_bounds_);
}

VoxelIndex MapSnapshot::voxel_index(const Vec3& p_W) const {
  const double inv = 1.0 / config_.voxel_size_m;
  auto f = [&](double x) {
    const double v = std::floor(x * inv);
    // Clamp far-away points to something that is outside every map but does not overflow.
    return static_cast<std::int32_t>(std::clamp(v, -1e9, 1e9));
  };
  return {f(p_W.x()), f(p_W.y()), f(p_W.z())};
}

Vec3 MapSnapshot::voxel_center(const VoxelIndex& v) const {
  return (Vec3(v.x, v.y, v.z).array() + 0.5) * config_.voxel_size_m;
}

bool MapSnapshot::voxel_in_bounds(const VoxelIndex& v) const {
  return v.x >= min_voxel_in_bounds_.x && v.y >= min_voxel_in_bounds_.y &&
         v.z >= min_voxel_in_bounds_.z && v.x <= max_voxel_in_bounds_.x &&
         v.y <= max_voxel_in_bounds_.y && v.z <= max_voxel_in_bounds_.z;
}

const TsdfVoxel* MapSnapshot::voxel(const VoxelIndex& v) const {
  const TsdfBlock* b = layer_->block(block_of_voxel(v));
  return b ? &b->voxels[local_linear(v)] : nullptr;
}

bool MapSnapshot::face_neighbour_has_front_band(const VoxelIndex& v) const {
  return detail::face_neighbour_has_front_band(v, [&](const VoxelIndex& n) { return voxel(n); });
}

VoxelState MapSnapshot::state(const VoxelIndex& v) const {
  const TsdfVoxel* vox = voxel(v);
  return vox ? vox->state(truncation_m()) : VoxelState::kUnseen;
}

std::optional<float> MapSnapshot::sdf_at(const Vec3& p_W) const {
  const double vs = config_.voxel_size_m;
  const Vec3 g = p_W / vs - Vec3::Constant(0.5);  // in voxel-centre coordinates
  const Vec3 base = g.array().floor();
  const Vec3 f = g - base;
  const VoxelIndex v0{static_cast<std::int32_t>(base.x()), static_cast<std::int32_t>(base.y()),
                      static_cast<std::int32_t>(base.z())};
  double sum = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const TsdfVoxel* vox = voxel(v0 + VoxelIndex{dx, dy, dz});
    if (!vox || vox->weight <= 0.0f) return std::nullopt;
    const double w =
        (dx ? f.x() : 1.0 - f.x()) * (dy ? f.y() : 1.0 - f.y()) * (dz ? f.z() : 1.0 - f.z());
    sum += w * vox->sdf_m;
  }
  return static_cast<float>(sum);
}

RayCastResult MapSnapshot::cast_ray(const Vec3& origin_W, const Vec3& direction_W,
                                    double max_distance_m) const {
  RayCastResult r;
  const double norm = direction_W.norm();
  if (!(norm > 0.0) || !origin_W.allFinite() || !std::isfinite(norm)) {
    r.hit = RayHit::kOutOfMap;
    r.point_m = origin_W;
    return r;
  }
  const Vec3 d = direction_W / norm;
  const double vs = config_.voxel_size_m;
  VoxelIndex v = voxel_index(origin_W);
  int step[3];
  double t_max[3], t_delta[3];
  const int vi[3] = {v.x, v.y, v.z};
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) {
      step[a] = 1;
      t_max[a] = ((vi[a] + 1) * vs - origin_W[a]) / d[a];
      t_delta[a] = vs / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      t_max[a] = (vi[a] * vs - origin_W[a]) / d[a];
      t_delta[a] = -vs / d[a];
    } else {
      step[a] = 0;
      t_max[a] = std::numeric_limits<double>::infinity();
      t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  const float trunc = truncation_m();
  double t_entry = 0.0;
  double prev_t = 0.0;
  float prev_sdf = trunc;
  while (t_entry <= max_distance_m) {
    const BlockIndex b = block_of_voxel(v);
    if (b.x < min_block_.x || b.y < min_block_.y || b.z < min_block_.z || b.x > max_block_.x ||
        b.y > max_block_.y || b.z > max_block_.z) {
      r.hit = RayHit::kOutOfMap;
      r.distance_m = t_entry;
      r.point_m = origin_W + t_entry * d;
      r.voxel = v;
      return r;
    }
    const TsdfVoxel* vox = voxel(v);
    if (!vox || vox->weight <= 0.0f) {
      r.hit = RayHit::kUnseen;
      r.distance_m = t_entry;
      r.point_m = origin_W + t_entry * d;
      r.voxel = v;
      return r;
    }
    if (vox->sdf_m <= 0.0f) {
      double t = t_entry;
      if (prev_sdf > 0.0f) t = prev_t + (t_entry - prev_t) * prev_sdf / (prev_sdf - vox->sdf_m);
      r.hit = RayHit::kSurface;
      r.distance_m = t;
      r.point_m = origin_W + t * d;
      r.voxel = v;
      return r;
    }
    prev_sdf = vox->sdf_m;
    prev_t = t_entry;
    // Step to the next voxel.
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    t_entry = t_max[a];
    t_max[a] += t_delta[a];
    if (a == 0) v.x += step[0];
    if (a == 1) v.y += step[1];
    if (a == 2) v.z += step[2];
  }
  r.hit = RayHit::kReachedEnd;
  r.distance_m = max_distance_m;
  r.point_m = origin_W + max_distance_m * d;
  return r;
}

bool MapSnapshot::is_ball_free(const Vec3& center_W, double radius_m, bool carve_counts_free,
                               const FreeRegion* also_free) const {
  if (!center_W.allFinite() || !(radius_m >= 0.0)) return false;
  const double vs = config_.voxel_size_m;
  const VoxelIndex lo = voxel_index(center_W - Vec3::Constant(radius_m));
  const VoxelIndex hi = voxel_index(center_W + Vec3::Constant(radius_m));
  const double r2 = radius_m * radius_m;
  const float min_clearance = voxel_size_m();
  const float trunc = truncation_m();
  const TsdfBlock* cached = nullptr;
  BlockIndex cached_index{std::numeric_limits<std::int32_t>::min(), 0, 0};
  for (std::int32_t z = lo.z; z <= hi.z; ++z) {
    for (std::int32_t y = lo.y; y <= hi.y; ++y) {
      for (std::int32_t x = lo.x; x <= hi.x; ++x) {
        // Distance from the centre to the voxel's cell.
        const double cx = std::clamp(center_W.x(), x * vs, (x + 1) * vs) - center_W.x();
        const double cy = std::clamp(center_W.y(), y * vs, (y + 1) * vs) - center_W.y();
        const double cz = std::clamp(center_W.z(), z * vs, (z + 1) * vs) - center_W.z();
        if (cx * cx + cy * cy + cz * cz > r2) continue;
        const VoxelIndex v{x, y, z};
        if (!voxel_in_bounds(v)) return false;
        const BlockIndex b = block_of_voxel(v);
        if (!(b == cached_index)) {
          cached_index = b;
          cached = layer_->block(b);
        }
        const TsdfVoxel* vox = cached ? &cached->voxels[local_linear(v)] : nullptr;
        if (!vox || vox->weight <= 0.0f) {
          if (carve_counts_free && (carve_.contains(voxel_center(v)) ||
                                    (also_free && also_free->contains(voxel_center(v))))) {
            continue;
          }
          return false;
        }
        if (vox->sdf_m >= trunc) continue;
        if (vox->sdf_m < min_clearance) return false;
      }
    }
  }
  return true;
}

std::vector<BlockIndex> MapSnapshot::changed_blocks_since(const MapSnapshot& older) const {
  std::vector<BlockIndex> out;
  layer_->for_each([&](const TsdfLayer::Entry& e) {
    const TsdfBlock* old = older.layer_->block(e.index);
    if (old != e.block.get()) out.push_back(e.index);
  });
  return out;
}

MemoryReport MapSnapshot::memory() const {
  MemoryReport m;
  m.blocks = layer_->size();
  m.voxels = m.blocks * kBlockVoxels;
  // make_shared puts the control block (two counters and a vtable pointer) next to the object.
  m.block_bytes = m.blocks * (sizeof(TsdfBlock) + 16);
  m.table_bytes = layer_->table_bytes();
  return m;
}

std::array<std::size_t, 3> MapSnapshot::state_counts() const {
  std::array<std::size_t, 3> counts{0, 0, 0};
  const float trunc = truncation_m();
  layer_->for_each([&](const TsdfLayer::Entry& e) {
    for (const TsdfVoxel& v : e.block->voxels) ++counts[static_cast<int>(v.state(trunc))];
  });
  return counts;
}

}  // namespace vantage::mapping
