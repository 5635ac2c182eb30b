// What view selection asks of the map. The closed loop adapts mapping::MapSnapshot to it
// (components/controller); tests can use analytic maps. Keeping view selection on this narrow
// interface is what lets a user plug in a different map (an OctoMap, a real robot's map server).
//
// Frames: world W, metres. Thread safety: implementations are immutable snapshots; every method
// is const and may be called concurrently.
#pragma once

#include <memory>
#include <vector>

#include "vantage/common/geometry.hpp"

namespace vantage::view_selection {

// What a line of sight meets first.
enum class SegmentHit { kClear, kSurface, kUnseen };

class MapQueries {
 public:
  virtual ~MapQueries() = default;
  // Edge length of a map voxel: the resolution that collision steps and bins use.
  virtual double voxel_size_m() const = 0;
  // The box the map covers; everything outside it reads as unseen.
  virtual Aabb bounds_m() const = 0;
  // True when the map has no observation of the voxel containing p (or p is outside the map).
  virtual bool is_unseen(const Vec3& p_W) const = 0;
  // True when p lies on a surface that the map holds but never measured from the side n_W
  // points to (mapping::MapConfig::unmeasured_surfaces_are_frontier): frontier although nothing
  // near it is unseen. Maps without that notion keep the default.
  virtual bool is_unmeasured_surface(const Vec3& /*p_W*/, const Vec3& /*n_W*/) const {
    return false;
  }
  // True when every voxel overlapping the ball is known free. Unseen counts as occupied, so a
  // robot never plans into space it has not seen.
  virtual bool is_ball_free(const Vec3& center_W, double radius_m) const = 0;
  // True when the segment from `from_W` to `to_W` crosses only known-free voxels: nothing seen
  // and nothing unseen blocks the line of sight.
  bool is_segment_free(const Vec3& from_W, const Vec3& to_W) const {
    return cast_segment(from_W, to_W) == SegmentHit::kClear;
  }
  // What the segment from `from_W` to `to_W` meets first: a seen surface (or the map's edge),
  // unseen space, or nothing (kClear: only known-free voxels).
  virtual SegmentHit cast_segment(const Vec3& from_W, const Vec3& to_W) const = 0;

  // Change tracking, for caches kept across maps (e.g. FreeSpaceGrid's cell validity).
  // A handle on this map's current state that stays valid while it is held (for an immutable
  // snapshot, a cheap copy); nullptr when the map cannot be kept (then nothing is cached).
  virtual std::shared_ptr<const MapQueries> retain() const { return nullptr; }
  // Appends world boxes that together cover every voxel whose state may differ between `older`
  // (a retain() of an earlier map) and this map. Returns false when that is unknown (another kind
  // of map, another grid): then anything may have changed.
  virtual bool changed_regions_since(const MapQueries& /*older*/,
                                     std::vector<Aabb>& /*regions*/) const {
    return false;
  }
};

}  // namespace vantage::view_selection
