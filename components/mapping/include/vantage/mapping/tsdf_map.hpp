// TsdfMap: the mutable TSDF map that the mapping component owns, integrating depth frames and
// publishing immutable MapSnapshots.
//
// Integration is projective and voxel-centric: each voxel of a block in the camera's frustum is
// projected into the depth image (nearest pixel); with d the measured z-depth and z the voxel's
// z-depth in the optical frame, sdf = d - z:
//   sdf >  truncation : free update (the voxel lies well in front of the measurement);
//   |sdf| <= truncation: TSDF band update, weight 1 per frame, running mean of sdf and color;
//   sdf < -truncation : no update (behind the surface: stays as it was).
// Pixels with no reading (0, NaN, +-inf, outside the camera's [min_range_m, max_range_m] or beyond
// max_integration_range_m) carry no information. Within IntegrationLimits, free-only readings make
// free updates only, and only the listed blocks are candidates. Blocks are allocated only where a
// frame changes a voxel, and only inside the padded bounds. Work is parallel over blocks (TBB),
// with the blocks outside the frustum or entirely behind the depth image culled by projecting their
// corners.
//
// Errors: a frame with an invalid pose (NaN/inf, or a rotation that is not orthonormal, e.g. from
// a non-unit quaternion) or whose depth image size does not match its intrinsics is rejected
// without touching the map: integrate() returns a status value (never throws in the loop); see
// to_string(IntegrationStatus) for the one-line message. The constructor throws
// std::invalid_argument for a bad MapConfig.
//
// Thread safety: one thread uses a TsdfMap (integrate, carve, snapshot, take_dirty); snapshots
// may be used by any thread.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include <tbb/task_arena.h>

#include "vantage/common/camera.hpp"
#include "vantage/mapping/layer.hpp"
#include "vantage/mapping/map_config.hpp"
#include "vantage/mapping/map_snapshot.hpp"

namespace vantage::mapping {

enum class IntegrationStatus : std::uint8_t {
  kOk,
  kInvalidPose,        // T_W_C has a NaN/inf or a non-orthonormal rotation
  kInvalidDepthImage,  // depth_m.size() != width * height, or bad intrinsics
};
// One-line description, e.g. "frame rejected: T_W_C is not a valid rigid transform (NaN/inf or
// non-unit quaternion)".
std::string_view to_string(IntegrationStatus status);

struct IntegrationLimits {
  // One per pixel, or empty: where nonzero, the reading only carves the free space in front of it
  // (sdf > truncation) and adds no surface: what is seen past the part being modeled.
  std::span<const std::uint8_t> free_only = {};
  // When not empty: only these (distinct) blocks are updated or allocated.
  std::span<const BlockIndex> blocks = {};
};

struct IntegrationResult {
  IntegrationStatus status = IntegrationStatus::kOk;
  std::size_t candidate_blocks = 0;  // blocks in the frustum before the depth cull
  std::size_t updated_blocks = 0;    // blocks with at least one changed voxel
  std::size_t allocated_blocks = 0;  // of those, newly allocated
  std::size_t copied_blocks = 0;     // of those, copied because a snapshot held them
  std::size_t valid_pixels = 0;
  bool ok() const { return status == IntegrationStatus::kOk; }
};

class TsdfMap {
 public:
  // Throws std::invalid_argument when config.validate() fails.
  explicit TsdfMap(const MapConfig& config);
  ~TsdfMap();
  TsdfMap(const TsdfMap&) = delete;
  TsdfMap& operator=(const TsdfMap&) = delete;

  const MapConfig& config() const { return config_; }

  // Marks every voxel whose centre lies in `region` (and inside the bounds) free with weight 1,
  // whatever it was. Meant for before the first frame; remembered as the collision exception
  // region (regions accumulate).
  void carve_free(const FreeRegion& region);

  // Integrates one frame (see the file comment). Not real-time safe only in that it allocates the
  // blocks it touches.
  IntegrationResult integrate(const DepthFrame& frame);
  // The same within limits (the objects' own models: a map of some pixels, near some places). A
  // free_only that is not empty and not one per pixel is a kInvalidDepthImage.
  IntegrationResult integrate(const DepthFrame& frame, const IntegrationLimits& limits);

  // An immutable snapshot of the map as it is now (O(blocks) pointer copies; no voxel copies).
  MapSnapshot snapshot();

  // The blocks changed since the consumer's last call, clearing the consumer's dirty bits.
  std::vector<BlockIndex> take_dirty(MapConsumer consumer);

  std::uint64_t integration_count() const { return integration_count_; }
  std::size_t block_count() const { return layer_.size(); }

 private:
  TsdfBlock* writable_block(TsdfLayer::Entry& entry);

  MapConfig config_;
  TsdfLayer layer_;
  FreeRegion carve_;
  std::uint64_t integration_count_ = 0;
  double last_stamp_s_ = 0.0;
  // Copy-on-write: blocks allocated in an epoch > shared_epoch_ are held by no snapshot and are
  // changed in place; the others are copied first.
  std::uint64_t epoch_ = 1;
  std::uint64_t shared_epoch_ = 0;
  std::shared_ptr<const TsdfLayer> last_snapshot_layer_;
  bool changed_since_snapshot_ = true;
  BlockIndex min_block_;
  BlockIndex max_block_;
  std::unique_ptr<tbb::task_arena> arena_;
  // Per-frame scratch, kept to avoid reallocation.
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace vantage::mapping
