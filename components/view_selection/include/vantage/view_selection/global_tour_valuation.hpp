// GLOBAL-TOUR: frontier clusters visited in the order of a tour (after FUEL, Zhou et al. 2021),
// instead of the nearest frontier first. In a large space, distance-to-cam leaves frontier
// behind and crosses the space again for it; a tour over every cluster plans the whole visit.
//
// Each update:
//  1. the view targets update the frontier clusters incrementally (frontier_clusters.hpp);
//  2. each cluster gets a viewpoint: among the candidates of its viewpoint_targets targets
//     nearest its centroid, the feasible one (candidate_feasible) with the shortest path from the
//     start of planning through the free-space grid;
//  3. costs: from the start to a cluster, that path plus rotation_weight times the rotation
//     (eq. 1), plus heading_change_weight times the angle between the planning start's last
//     direction of travel and the line to the viewpoint; between two clusters, the grid path
//     between their viewpoints plus the rotation. Paths between clusters come from one grid search
//     per cluster viewpoint, cached while the viewpoint stays within a grid cell; at most
//     max_searches_per_update searches per update (new viewpoints first, then the oldest rows); a
//     pair not yet searched costs a lower bound, the larger of its straight line and |d(start, a) -
//     d(start, b)| (the start's row is exact);
//  4. the tour (tour.hpp) is the previous one refined, or a new one if that is cheaper; with
//     commit_first_cluster the cluster nearest the previous tour's first one (within half
//     cluster_max_extent_m) stays first, so that a region is finished before the order flips;
//     with local_radius_m the clusters within that grid path of the start all come first;
//  5. values: a target of the cluster at tour position r (of K reachable clusters; clusters with
//     no reachable viewpoint come last, r = K) gets (K - r + e^{-D_v}) / (K + 1), D_v the view
//     distance from the start to its nearest candidate (eq. 1 with the roll free, as view
//     selection orders a target's poses): the tour's first cluster first, its targets nearest
//     first (with local_nearest_first the local clusters share r = 0: nearest first among them).
//     Values lie in [0, 1].
//
// Thread safety: one thread uses an instance (view selection's).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "vantage/view_selection/free_space_grid.hpp"
#include "vantage/view_selection/frontier_clusters.hpp"
#include "vantage/view_selection/tour.hpp"
#include "vantage/view_selection/valuation.hpp"

namespace vantage::view_selection {

struct GlobalTourStats {
  std::size_t clusters = 0;          // frontier clusters of the last update
  std::size_t clusters_in_tour = 0;  // of those, with a reachable viewpoint
  std::size_t searches = 0;          // grid searches from viewpoints, last update
  std::size_t unsearched_pairs = 0;  // cluster pairs not searched (a lower bound's cost)
  double tour_cost_me = 0.0;         // of the last tour, meter-equivalents
};

class GlobalTourValuation final : public Valuation {
 public:
  // Throws std::invalid_argument for invalid options.
  explicit GlobalTourValuation(GlobalTourOptions options = {});

  std::string_view name() const override { return "global-tour"; }
  // Throws std::invalid_argument without input.plan_start.
  void evaluate(const ValuationInput& input, std::span<double> values) override;

  const FrontierClusters& clusters() const { return clusters_; }
  // The last tour: the ids of the clusters in visiting order, and each one's viewpoint.
  const std::vector<std::uint64_t>& tour() const { return tour_ids_; }
  const std::vector<Isometry3>& tour_viewpoints() const { return tour_viewpoints_; }
  const GlobalTourStats& last_stats() const { return stats_; }

 private:
  struct Row {
    Vec3 source_W = Vec3::Zero();                        // the viewpoint searched from
    std::uint64_t searched_at = 0;                       // evaluation count of the search
    std::unordered_map<std::uint64_t, double> length_m;  // to other clusters' viewpoints
  };
  void prepare_grid(const ValuationInput& input);

  GlobalTourOptions options_;
  FrontierClusters clusters_;
  std::optional<FreeSpaceGrid> grid_;
  std::unordered_map<std::uint64_t, Row> rows_;  // by cluster id
  std::vector<std::uint64_t> tour_ids_;
  std::vector<Isometry3> tour_viewpoints_;
  std::vector<robot::CollisionSphere> spheres_;
  std::uint64_t evaluations_ = 0;
  std::optional<Vec3> first_centroid_W_;  // of the last tour's first cluster
  std::optional<Vec3> last_start_W_;      // the planning start of the last evaluation
  std::optional<Vec3> heading_W_;         // unit: the planning start's last direction of travel
  GlobalTourStats stats_;
};

}  // namespace vantage::view_selection
