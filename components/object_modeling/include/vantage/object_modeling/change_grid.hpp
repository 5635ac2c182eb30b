// ChangeGrid: the per-frame change evidence of ChangeDetector fused over frames in a sparse voxel
// grid (paper §7.3: voxels that project to a pixel with depth in [z - 2 sigma_z, z + 2 sigma_z]
// receive the pixel's p(m)), so that what one noisy frame says is weighed against the others.
//
// Two channels per voxel, each a log-odds with a frame stamp:
//   added    at the measured surface: "something new is here" (p_added of the pixel);
//   removed  at the background surface: "the background surface is gone" (the pixel's p_removed
//            given that nothing new stands in front: p_removed / (1 - p_added), only where
//            p_added < 0.5; a new object in front hides the background and says nothing of it).
// Voxel-centric: a voxel takes the evidence of the one evaluated pixel its centre projects to,
// and only when its z-depth lies within the band of that pixel (band_sigmas * sigma of the
// pixel, but at least half a voxel diagonal, so that every surface crossing has a voxel
// updated); once per frame whatever the number of pixels that see it. Per-frame probabilities
// are clamped to [1 - max_frame_probability, max_frame_probability] and the sums to
// +-max_logodds, so one frame cannot overturn an established belief. Voxels are found by walking
// the band along rays spaced 2/3 of a voxel apart at their depth (not every evaluated pixel's:
// many see the same voxel). Work per frame is proportional to the pixels evaluated, not to the
// video's length. The rays are walked in parallel (bands of image rows, in the caller's TBB
// arena) and the voxels fused in row order: the result does not depend on the threads.
//
// Frames: world W (metres), the grid of voxel size voxel_size_m with voxel (i, j, k) centred at
// ((i, j, k) + 0.5) * voxel_size_m, like the map. Thread safety: integrate() and the queries
// from one thread; snapshot() gives an immutable copy (copy-on-write blocks) for other threads.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_set>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/common/geometry.hpp"
#include "vantage/mapping/layer.hpp"
#include "vantage/object_modeling/change_detection.hpp"

namespace vantage::object_modeling {

struct ChangeVoxel {
  float added_logodds = 0.0f;
  float removed_logodds = 0.0f;
  std::uint32_t added_frame = 0;  // the last frame that updated the channel; 0 = never
  std::uint32_t removed_frame = 0;
};
using ChangeBlock = mapping::Block<ChangeVoxel>;
using ChangeLayer = mapping::Layer<ChangeBlock>;

struct ChangeGridConfig {
  double voxel_size_m = 0.02;
  Aabb bounds_m{Vec3(-2.0, -2.0, -0.5), Vec3(2.0, 2.0, 2.5)};  // world frame; nothing outside
  double band_sigmas = 2.0;
  double max_frame_probability = 0.95;
  double max_logodds = 6.0;
  // Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

// p(m) = 1 / (1 + exp(-logodds)).
inline double probability_of_logodds(double l) {
  return 1.0 / (1.0 + std::exp(-l));
}

// An immutable view of the grid (shares blocks with the grid that made it).
class ChangeGridSnapshot {
 public:
  ChangeGridSnapshot() = default;
  ChangeGridSnapshot(ChangeGridConfig config, std::shared_ptr<const ChangeLayer> layer,
                     std::uint32_t frames,
                     std::shared_ptr<const std::vector<mapping::BlockIndex>> warm_added = {},
                     std::shared_ptr<const std::vector<mapping::BlockIndex>> warm_removed = {});
  // The blocks in which some voxel's channel log-odds has ever been above 0: outside them no
  // point has p > 0.5 in that channel (a prefilter for labeling meshes). Null: not tracked
  // (every block may be warm).
  const std::vector<mapping::BlockIndex>* warm_blocks(bool added) const {
    return added ? warm_added_.get() : warm_removed_.get();
  }
  // Trilinear interpolation of the channel's log-odds over the 8 voxel centres around p_W,
  // normalized over those the channel has evidence for; nullopt when none has.
  std::optional<double> added_logodds_at(const Vec3& p_W) const;
  std::optional<double> removed_logodds_at(const Vec3& p_W) const;
  // p(m), 0.5 (no evidence either way) where the channel has none.
  double p_added_at(const Vec3& p_W) const;
  double p_removed_at(const Vec3& p_W) const;
  const ChangeVoxel* voxel(const mapping::VoxelIndex& v) const;
  const ChangeLayer& layer() const { return *layer_; }
  const ChangeGridConfig& config() const { return config_; }
  std::uint32_t frames() const { return frames_; }

 private:
  template <class Channel>
  std::optional<double> interpolate(const Vec3& p_W, Channel channel) const;
  ChangeGridConfig config_;
  std::shared_ptr<const ChangeLayer> layer_ = std::make_shared<ChangeLayer>();
  std::uint32_t frames_ = 0;
  std::shared_ptr<const std::vector<mapping::BlockIndex>> warm_added_, warm_removed_;
};

struct ChangeIntegrationStats {
  std::size_t added_updates = 0;    // voxels whose added channel was updated
  std::size_t removed_updates = 0;  // voxels whose removed channel was updated
  std::size_t blocks = 0;           // blocks in the grid after the frame
};

class ChangeGrid {
 public:
  // Throws std::invalid_argument for a bad config.
  explicit ChangeGrid(ChangeGridConfig config);

  // Fuses one frame's change image (from ChangeDetector::detect on the same frame).
  ChangeIntegrationStats integrate(const DepthFrame& frame, const ChangeImage& image);

  // The grid as it is now; O(blocks) pointer copies. Later integrations copy a block that a
  // snapshot may hold before changing it (copy-on-write epochs, as the TSDF map does).
  ChangeGridSnapshot snapshot();
  std::uint32_t frames() const { return frame_; }
  std::size_t block_count() const { return layer_->size(); }

 private:
  const ChangeVoxel* find_voxel(const mapping::VoxelIndex& v) const;  // nullptr: no block
  ChangeVoxel* writable_voxel(const mapping::VoxelIndex& v);

  ChangeGridConfig config_;
  std::shared_ptr<ChangeLayer> layer_;
  std::uint32_t frame_ = 0;
  // Warm blocks (ChangeGridSnapshot::warm_blocks) per channel, shared with snapshots until the
  // next change.
  struct WarmBlocks {
    std::unordered_set<mapping::BlockIndex, mapping::Index3Hash> set;
    std::shared_ptr<const std::vector<mapping::BlockIndex>> list =
        std::make_shared<const std::vector<mapping::BlockIndex>>();
    bool changed = false;
    // Consecutive voxels mostly share a block: the last one added is not looked up again.
    void add(const mapping::BlockIndex& b) {
      if (has_last && last == b) return;
      changed |= set.insert(b).second;
      last = b;
      has_last = true;
    }
    mapping::BlockIndex last;
    bool has_last = false;
    const std::shared_ptr<const std::vector<mapping::BlockIndex>>& shared();
  };
  WarmBlocks warm_added_, warm_removed_;
  // Blocks allocated in an epoch > shared_epoch_ are held by no snapshot: changed in place.
  std::uint64_t epoch_ = 1;
  std::uint64_t shared_epoch_ = 0;
  mapping::VoxelIndex min_voxel_, max_voxel_;
  // integrate()'s voxels to fuse, per band of image rows (kept: no allocation per frame).
  struct Offer {
    mapping::VoxelIndex v;
    std::uint32_t k;  // the evaluated pixel the voxel's centre projects to
    bool added, removed;
  };
  std::vector<std::vector<Offer>> offers_;
  // The block of the last writable_voxel() call (consecutive samples mostly share a block).
  mapping::BlockIndex cached_index_;
  ChangeBlock* cached_block_ = nullptr;
};

}  // namespace vantage::object_modeling
