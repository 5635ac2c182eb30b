// The ground-truth figures of a run (surface coverage and free-space completeness, what
// sim::GroundTruth computes over every sample) kept up to date with work that follows what the
// map changed: after the first snapshot, only the samples that may read a block changed since the
// previous snapshot are evaluated again. The figures are exactly GroundTruth's.
//
// Why that is exact: make_observed_predicate reads voxels at most 5 voxels (per axis) from a
// sample's own voxel and make_known_free_predicate its own voxel only, so a sample's answer can
// change only when its block or one of the 26 blocks around it changed (a block is 8 voxels on a
// side; the constructor checks the reach against it). Changed blocks are those whose
// modified_count is above the last snapshot's integration count.
//
// Thread safety: one thread uses an instance (the monitor's); the samples of one update are
// evaluated in parallel (TBB).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_map>
#include <vector>

#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/sim/ground_truth.hpp"

namespace vantage::controller {

struct CoverageTrackerStats {
  std::size_t surface_evaluated = 0;  // samples evaluated by the last update
  std::size_t free_evaluated = 0;     // free cells evaluated by the last update
  std::size_t changed_blocks = 0;     // map blocks changed since the update before
  bool full = false;                  // the last update evaluated everything
};

class CoverageTracker {
 public:
  explicit CoverageTracker(std::shared_ptr<const sim::GroundTruth> truth);

  // Brings the figures to `snapshot`: everything on the first call, or when the snapshot is not
  // a later state of the map seen before (its voxel size differs or its integration count went
  // back); afterwards the samples around the changed blocks.
  void update(const mapping::MapSnapshot& snapshot);

  double coverage() const;      // GroundTruth::surface_coverage of the last snapshot
  double completeness() const;  // GroundTruth::free_space_completeness of the last snapshot
  const CoverageTrackerStats& last_stats() const { return stats_; }

 private:
  void index_samples(const mapping::MapSnapshot& snapshot);
  void evaluate_free_in_block(const mapping::MapSnapshot& snapshot,
                              const mapping::BlockIndex& block);
  // Evaluates the samples by_block_[first, second) of each range in parallel (TBB), updating
  // observed_; returns the change of the observed count and the samples evaluated.
  std::pair<std::int64_t, std::size_t> evaluate_samples(
      const std::function<bool(const Vec3&, const Vec3&)>& observed,
      const std::vector<std::pair<std::uint32_t, std::uint32_t>>& ranges);

  std::shared_ptr<const sim::GroundTruth> truth_;
  double voxel_size_m_ = 0.0;  // of the indexed map; 0 before the first update
  std::uint64_t last_count_ = 0;
  // Observable samples grouped by the block of their voxel: sample ids and each block's range.
  std::vector<std::uint32_t> by_block_;
  std::unordered_map<mapping::BlockIndex, std::pair<std::uint32_t, std::uint32_t>,
                     mapping::Index3Hash>
      block_range_;
  std::vector<std::uint8_t> observed_;          // per observable sample
  std::vector<std::uint64_t> known_free_bits_;  // per cell of the ground truth's free grid
  std::size_t observed_count_ = 0;
  std::size_t known_free_count_ = 0;
  CoverageTrackerStats stats_;
};

}  // namespace vantage::controller
