// MapQueries over a mapping::MapSnapshot: how the closed loop's view selection reads the map.
// Optionally with a region known to be empty that the map has not seen (the robot's body where
// execution restarted from a measured state: nothing solid can be where the robot is), whose
// unseen voxels count as free for collision like those of the initial carve.
// Thread safety: immutable; holds the snapshot alive for as long as it exists.
#pragma once

#include <algorithm>
#include <memory>
#include <vector>

#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/view_selection/map_queries.hpp"

namespace vantage::view_selection {

class SnapshotQueries final : public MapQueries {
 public:
  explicit SnapshotQueries(std::shared_ptr<const mapping::MapSnapshot> snapshot,
                           std::shared_ptr<const mapping::FreeRegion> also_free = nullptr)
      : snapshot_(std::move(snapshot)), also_free_(std::move(also_free)) {}

  double voxel_size_m() const override { return snapshot_->voxel_size_m(); }
  Aabb bounds_m() const override { return snapshot_->config().bounds_m; }
  bool is_unseen(const Vec3& p_W) const override {
    return snapshot_->state_at(p_W) == mapping::VoxelState::kUnseen;
  }
  bool is_unmeasured_surface(const Vec3& p_W, const Vec3& n_W) const override {
    if (!snapshot_->config().unmeasured_surfaces_are_frontier) return false;
    const double vs = snapshot_->voxel_size_m();
    const mapping::VoxelIndex f = snapshot_->voxel_index(p_W + 0.5 * vs * n_W);
    const auto* front = snapshot_->voxel(f);
    const auto* back = snapshot_->voxel(snapshot_->voxel_index(p_W - 0.5 * vs * n_W));
    if (!(front && back && front->weight > 0.0f && back->weight > 0.0f && front->sdf_m > 0.0f &&
          back->sdf_m < 0.0f && !(front->flags & mapping::kVoxelFrontBand))) {
      return false;
    }
    // As the mesher labels it: a flagged face neighbour counts as measured.
    return !snapshot_->face_neighbour_has_front_band(f);
  }
  bool is_ball_free(const Vec3& center_W, double radius_m) const override {
    return snapshot_->is_ball_free(center_W, radius_m, true, also_free_.get());
  }
  SegmentHit cast_segment(const Vec3& from_W, const Vec3& to_W) const override {
    const Vec3 d = to_W - from_W;
    const double length = d.norm();
    if (length <= 0.0) {
      switch (snapshot_->state_at(from_W)) {
        case mapping::VoxelState::kFree:
          return SegmentHit::kClear;
        case mapping::VoxelState::kUnseen:
          return SegmentHit::kUnseen;
        case mapping::VoxelState::kNearSurface:
          return SegmentHit::kSurface;
      }
    }
    switch (snapshot_->cast_ray(from_W, d, length).hit) {
      case mapping::RayHit::kReachedEnd:
        return SegmentHit::kClear;
      case mapping::RayHit::kUnseen:
        return SegmentHit::kUnseen;
      case mapping::RayHit::kSurface:
      case mapping::RayHit::kOutOfMap:
        return SegmentHit::kSurface;
    }
    return SegmentHit::kSurface;
  }
  std::shared_ptr<const MapQueries> retain() const override {
    return std::make_shared<SnapshotQueries>(snapshot_, also_free_);
  }
  // The boxes of the blocks that differ (by pointer: the map copies a block before changing it)
  // from an older snapshot on the same grid with the same initial carve and region known empty.
  bool changed_regions_since(const MapQueries& older, std::vector<Aabb>& regions) const override {
    const auto* o = dynamic_cast<const SnapshotQueries*>(&older);
    if (o == nullptr || !same_grid(*o->snapshot_, *snapshot_) ||
        !same_region(o->also_free_.get(), also_free_.get())) {
      return false;
    }
    const double block_m = mapping::kBlockSide * snapshot_->config().voxel_size_m;
    for (const mapping::BlockIndex& b : snapshot_->changed_blocks_since(*o->snapshot_)) {
      const Vec3 lo(b.x * block_m, b.y * block_m, b.z * block_m);
      regions.push_back({lo, lo + Vec3::Constant(block_m)});
    }
    return true;
  }
  const mapping::MapSnapshot& snapshot() const { return *snapshot_; }

 private:
  static bool same_box(const Aabb& x, const Aabb& y) {
    return x.min_m == y.min_m && x.max_m == y.max_m;
  }
  static bool same_region(const mapping::FreeRegion& fa, const mapping::FreeRegion& fb) {
    return std::equal(fa.boxes.begin(), fa.boxes.end(), fb.boxes.begin(), fb.boxes.end(),
                      same_box) &&
           std::equal(fa.spheres.begin(), fa.spheres.end(), fb.spheres.begin(), fb.spheres.end(),
                      [](const mapping::Sphere& x, const mapping::Sphere& y) {
                        return x.center_m == y.center_m && x.radius_m == y.radius_m;
                      });
  }
  // Absent and empty are the same region.
  static bool same_region(const mapping::FreeRegion* a, const mapping::FreeRegion* b) {
    const mapping::FreeRegion none;
    return same_region(a ? *a : none, b ? *b : none);
  }
  static bool same_grid(const mapping::MapSnapshot& a, const mapping::MapSnapshot& b) {
    const mapping::MapConfig &ca = a.config(), &cb = b.config();
    return ca.voxel_size_m == cb.voxel_size_m && ca.truncation_voxels == cb.truncation_voxels &&
           same_box(ca.bounds_m, cb.bounds_m) && same_region(a.initial_carve(), b.initial_carve());
  }
  std::shared_ptr<const mapping::MapSnapshot> snapshot_;
  std::shared_ptr<const mapping::FreeRegion> also_free_;  // may be null
};

}  // namespace vantage::view_selection
