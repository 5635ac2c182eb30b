// MapSnapshot: an immutable view of the TSDF map after a whole number of integrated frames.
//
// A snapshot shares its blocks with the map (std::shared_ptr<const TsdfBlock>); the map copies a
// block before changing it, so a snapshot never changes, never sees a half-integrated frame, and
// holding one never makes the mapper wait. The memory of replaced blocks is released when the last
// snapshot that holds them goes away.
//
// Queries take world-frame points (metres). Points outside the map's padded bounds read as unseen.
// Thread safety: all methods are const and may be called from any number of threads at once.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/mapping/layer.hpp"
#include "vantage/mapping/map_config.hpp"
#include "vantage/mapping/voxel.hpp"

namespace vantage::mapping {

enum class RayHit : std::uint8_t {
  kSurface,    // reached the first voxel behind a surface (signed distance <= 0)
  kUnseen,     // reached the first unseen voxel
  kOutOfMap,   // left the map's padded bounds
  kReachedEnd  // travelled max_distance_m through observed free space
};

struct RayCastResult {
  RayHit hit = RayHit::kReachedEnd;
  double distance_m = 0.0;  // along the (normalized) direction, where the ray stopped
  Vec3 point_m = Vec3::Zero();
  VoxelIndex voxel;  // the voxel where it stopped (meaningless for kReachedEnd)
};

struct MemoryReport {
  std::size_t blocks = 0;
  std::size_t voxels = 0;       // blocks * 512
  std::size_t block_bytes = 0;  // blocks * sizeof(TsdfBlock) + shared_ptr control blocks
  std::size_t table_bytes = 0;  // the hash table
  std::size_t total_bytes() const { return block_bytes + table_bytes; }
  double bytes_per_voxel() const {
    return voxels ? static_cast<double>(total_bytes()) / static_cast<double>(voxels) : 0.0;
  }
};

class MapSnapshot {
 public:
  MapSnapshot() = default;  // an empty map with a default config
  MapSnapshot(MapConfig config, std::shared_ptr<const TsdfLayer> layer, FreeRegion carve,
              std::uint64_t integration_count, double stamp_s);

  const MapConfig& config() const { return config_; }
  const TsdfLayer& layer() const { return *layer_; }
  // Frames integrated into this snapshot, and the stamp of the last one (s).
  std::uint64_t integration_count() const { return integration_count_; }
  double stamp_s() const { return stamp_s_; }
  // The initial free region that was carved (the collision query's exception region).
  const FreeRegion& initial_carve() const { return carve_; }

  // --- grid geometry
  float voxel_size_m() const { return static_cast<float>(config_.voxel_size_m); }
  float truncation_m() const { return config_.truncation_m(); }
  VoxelIndex voxel_index(const Vec3& p_W) const;
  Vec3 voxel_center(const VoxelIndex& v) const;
  // Whether the voxel's centre lies inside the (unpadded) bounds.
  bool voxel_in_bounds(const VoxelIndex& v) const;
  // The inclusive block index range that may hold blocks (bounds padded by one block).
  BlockIndex min_block() const { return min_block_; }
  BlockIndex max_block() const { return max_block_; }

  // --- voxel queries
  // The voxel, or nullptr when its block was never allocated (then it is unseen).
  const TsdfVoxel* voxel(const VoxelIndex& v) const;
  VoxelState state(const VoxelIndex& v) const;
  VoxelState state_at(const Vec3& p_W) const { return state(voxel_index(p_W)); }
  // Whether one of the 6 face neighbours of v carries kVoxelFrontBand. The positive voxel of a
  // crossing counts as measured when it or such a neighbour does
  // (MapConfig::unmeasured_surfaces_are_frontier): at an edge or corner of a thin object the
  // voxel in front of the crossing lies diagonally off the faces that rays measured.
  bool face_neighbour_has_front_band(const VoxelIndex& v) const;
  // Trilinear interpolation of the signed distance (m) over the 8 voxel centres around p_W;
  // nullopt when any of them is unseen.
  std::optional<float> sdf_at(const Vec3& p_W) const;

  // Walks the voxels along origin + t * direction (direction need not be unit; it is
  // normalized), t in [0, max_distance_m], and stops at the first voxel with signed distance
  // <= 0 (kSurface; distance interpolated between the last positive voxel and this one), the first
  // unseen voxel (kUnseen) or the padded bounds (kOutOfMap). The voxel containing the origin is
  // included. For visibility: a target is visible when the ray reaches it (kReachedEnd with
  // max_distance_m = distance to the target minus a margin).
  RayCastResult cast_ray(const Vec3& origin_W, const Vec3& direction_W,
                         double max_distance_m) const;

  // Whether every voxel whose cell intersects the ball is free for collision: state free, or near
  // surface with signed distance >= one voxel. Unseen voxels count as occupied, except (when
  // carve_counts_free) those whose centre lies inside the initial carve or inside also_free (a
  // region the caller knows to be empty, e.g. the robot's body where it was measured to be).
  // Outside the bounds counts as occupied.
  bool is_ball_free(const Vec3& center_W, double radius_m, bool carve_counts_free = true,
                    const FreeRegion* also_free = nullptr) const;

  // Blocks whose contents differ from `older` (block pointer identity; a block absent in older
  // counts as changed). Cost: O(blocks).
  std::vector<BlockIndex> changed_blocks_since(const MapSnapshot& older) const;

  std::size_t block_count() const { return layer_->size(); }
  MemoryReport memory() const;
  // Counts of voxels in each state over the allocated blocks: {unseen, free, near surface}.
  std::array<std::size_t, 3> state_counts() const;

 private:
  MapConfig config_;
  std::shared_ptr<const TsdfLayer> layer_ = std::make_shared<TsdfLayer>();
  FreeRegion carve_;
  std::uint64_t integration_count_ = 0;
  double stamp_s_ = 0.0;
  BlockIndex min_block_;
  BlockIndex max_block_;
  VoxelIndex min_voxel_in_bounds_;
  VoxelIndex max_voxel_in_bounds_;
  void init_geometry();
};

// Block index range of a config's padded bounds, and the voxel range whose centres lie inside the
// bounds (both inclusive). Shared by the map, its snapshots and the mesher.
void block_range(const MapConfig& config, BlockIndex& min_block, BlockIndex& max_block);
void voxel_range_in_bounds(const MapConfig& config, VoxelIndex& min_voxel, VoxelIndex& max_voxel);

}  // namespace vantage::mapping
