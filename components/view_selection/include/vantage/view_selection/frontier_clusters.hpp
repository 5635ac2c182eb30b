// Frontier clusters (after FUEL's frontier information structure, Zhou et al. 2021): the view
// targets grouped into connected regions of frontier, kept up to date between updates with work
// proportional to what changed rather than to the whole frontier.
//
// Definition (what the incremental update must reproduce exactly): the targets fall into cubic
// cells of edge cell_m; occupied cells that share a face, edge or corner (26-neighbours) form a
// component; a component whose bounding box is longer than max_extent_m along some axis is cut
// in two at the median cell along its longest axis, recursively, so that a cluster can be seen
// from a few viewpoints. A cluster is therefore a pure function of its component's cells.
//
// update() diffs the occupied cells against the previous update's, then re-derives only the
// components that lost a cell or touch a new one (a removed cell may split a component, a new
// one may merge several; either may change how the component is cut); the other clusters keep
// their ids and cells. rebuild() derives every
// component from scratch (the reference the tests compare against).
//
// Units: metres, world frame. Thread safety: one thread uses an instance.
#pragma once

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/view_selection/view_target.hpp"

namespace vantage::view_selection {

struct FrontierClustersConfig {
  double cell_m = 0.4;        // edge of a clustering cell
  double max_extent_m = 2.0;  // longest bounding-box side of a cluster before it is cut
};

// A cell of the clustering grid: integer coordinates floor(p / cell_m).
struct ClusterCell {
  std::int32_t x = 0, y = 0, z = 0;
  friend bool operator==(const ClusterCell&, const ClusterCell&) = default;
  friend auto operator<=>(const ClusterCell&, const ClusterCell&) = default;
};

struct FrontierCluster {
  std::uint64_t id = 0;            // stable while the cluster's cells do not change
  std::vector<ClusterCell> cells;  // sorted
  Vec3 centroid_W = Vec3::Zero();  // mean of its targets' positions (last update)
  std::uint32_t target_count = 0;  // targets of the last update in its cells
};

struct FrontierClustersStats {
  std::size_t cells = 0;            // occupied cells
  std::size_t cells_added = 0;      // of the last update
  std::size_t cells_removed = 0;    // of the last update
  std::size_t cells_relabeled = 0;  // cells whose component the last update re-derived
  std::size_t clusters = 0;
  std::size_t clusters_changed = 0;  // clusters the last update created (new ids)
};

class FrontierClusters {
 public:
  // Throws std::invalid_argument when cell_m or max_extent_m is not positive and finite.
  explicit FrontierClusters(FrontierClustersConfig config = {});

  // Brings the clusters to `targets` incrementally.
  void update(std::span<const ViewTarget> targets);
  // The same result, derived from scratch.
  void rebuild(std::span<const ViewTarget> targets);

  // Sorted by id. Ids are never reused.
  const std::vector<FrontierCluster>& clusters() const { return clusters_; }
  // Index into clusters() of target t of the last update.
  std::span<const std::uint32_t> cluster_of_target() const { return target_cluster_; }
  const FrontierClustersStats& stats() const { return stats_; }
  const FrontierClustersConfig& config() const { return config_; }
  ClusterCell cell_of(const Vec3& p_W) const;

 private:
  struct CellHash {
    std::size_t operator()(const ClusterCell& c) const;
  };
  // Occupied cells of `targets` (sorted) and each target's cell.
  void collect_cells(std::span<const ViewTarget> targets, std::vector<ClusterCell>& cells,
                     std::vector<ClusterCell>& target_cells) const;
  // Components of `seeds` within the occupied cells, each cut into clusters with new ids.
  void derive(std::vector<ClusterCell> seeds);
  void cut(std::vector<ClusterCell> cells, std::uint64_t component);
  void forget_cluster(std::uint64_t id);
  void finish(std::span<const ViewTarget> targets, const std::vector<ClusterCell>& target_cells);

  FrontierClustersConfig config_;
  std::unordered_map<ClusterCell, std::uint64_t, CellHash> cluster_of_cell_;  // occupied cells
  std::unordered_map<std::uint64_t, std::vector<ClusterCell>> cells_of_cluster_;
  std::unordered_map<std::uint64_t, std::uint64_t> component_of_cluster_;
  std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> clusters_of_component_;
  std::vector<FrontierCluster> clusters_;
  std::vector<std::uint32_t> target_cluster_;
  std::uint64_t next_id_ = 1;
  std::uint64_t next_component_ = 1;
  FrontierClustersStats stats_;
};

}  // namespace vantage::view_selection
