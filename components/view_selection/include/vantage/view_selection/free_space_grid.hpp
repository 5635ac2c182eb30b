// A coarse grid graph over the map's known-free space, for approximate traversal costs (paper
// §7.1, TRAVERSAL-COST, after Wettach et al.) and for planners that need a route rather than a
// straight line.
//
// Nodes: the centres of the cells of edge cell_m that tile the map's bounds, where a ball of
// radius clearance_m is known free (MapQueries::is_ball_free; unseen space counts as occupied).
// Edges join the 26 neighbours, weighted by the distance of their centres; a diagonal edge also
// needs every cell of the sub-cube it crosses to be free (no corner cutting). A point off the
// grid (a camera position) joins the free nodes within one cell diagonal (sqrt(3) cell_m) of it,
// and the source joins a goal directly when they are at most cell_m apart. Path lengths are
// therefore never shorter than the straight line.
//
// compute_distances() runs single-source Dijkstra over the whole free space connected to the
// source; path_length_to() then answers any point with a few lookups. Cell validity is evaluated
// lazily, only for the cells the search touches, and cached across maps: each search first
// forgets the cells that the map's changes since the previous search may affect
// (MapQueries::changed_regions_since; all of them when the map cannot tell) and re-evaluates
// those that were known, in parallel (TBB).
//
// Units: metres, world frame. Thread safety: compute_distances() and is_free_cell() are used by
// one thread at a time; path_length_to() is const and may run concurrently between searches.
// Cost of a search: O(n log n) in the cells reached plus one is_ball_free per cell evaluated.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "vantage/robot/robot_model.hpp"
#include "vantage/view_selection/map_queries.hpp"

namespace vantage::view_selection {

struct FreeSpaceGridConfig {
  double cell_m = 0.1;       // edge of a grid cell
  double clearance_m = 0.1;  // radius of the ball that must be known free around a node
};

struct FreeSpaceGridStats {
  std::size_t cells = 0;              // cells of the grid
  std::size_t cells_evaluated = 0;    // is_ball_free calls of the last query
  std::size_t cells_invalidated = 0;  // cached cells forgotten before the last query
  std::size_t cells_settled = 0;      // nodes the last search reached
  bool cache_reset = false;           // the last query started from an empty cache
};

// The clearance of a grid for `robot` at `q` (m): the radius of its largest collision sphere (the
// free-flyer's one sphere), at least half a voxel of `map` for a robot without spheres. `scratch`
// receives the spheres.
double grid_clearance_m(const robot::RobotModel& robot, const robot::Configuration& q,
                        const MapQueries& map, std::vector<robot::CollisionSphere>& scratch);

class FreeSpaceGrid {
 public:
  // Throws std::invalid_argument when cell_m or clearance_m is not positive and finite.
  explicit FreeSpaceGrid(FreeSpaceGridConfig config = {});
  ~FreeSpaceGrid();
  FreeSpaceGrid(FreeSpaceGrid&&) noexcept;
  FreeSpaceGrid& operator=(FreeSpaceGrid&&) noexcept;

  // Shortest path lengths through the grid from source_W to every node connected to it.
  void compute_distances(const MapQueries& map, const Vec3& source_W);
  // Length (m) of the shortest path from the last search's source to p_W: through the free nodes
  // p_W joins, or straight when it is within cell_m of the source; +infinity when no path
  // connects them (or before any search). Evaluates no cell.
  double path_length_to(const Vec3& p_W) const;
  // Whether the cell containing p_W is a free node of `map` (false outside the bounds).
  bool is_free_cell(const MapQueries& map, const Vec3& p_W);

  const FreeSpaceGridConfig& config() const { return config_; }
  const FreeSpaceGridStats& last_stats() const { return stats_; }

 private:
  enum class Cell : std::uint8_t { kUnknown, kFree, kBlocked };
  void sync(const MapQueries& map);
  bool free(const MapQueries& map, std::int64_t cell);
  std::int64_t cell_of(const Vec3& p_W) const;  // -1 outside the grid
  Vec3 center(std::int64_t cell) const;
  // Calls f(node, squared distance) for the cells whose centres lie within one cell diagonal of
  // p.
  template <class F>
  void for_each_join(const Vec3& p_W, F&& f) const;

  FreeSpaceGridConfig config_;
  FreeSpaceGridStats stats_;
  Aabb bounds_;
  int n_[3] = {0, 0, 0};
  std::vector<Cell> cells_;
  std::shared_ptr<const MapQueries> previous_;  // the map the cache describes
  // The last search.
  Vec3 source_ = Vec3::Zero();
  std::vector<double> distance_;  // +infinity: not reached
  // Scratch.
  std::vector<std::uint8_t> settled_;
  std::vector<std::pair<double, std::uint32_t>> heap_;
  std::vector<Aabb> regions_;
  std::vector<std::uint32_t> stale_;  // known cells to re-evaluate
};

}  // namespace vantage::view_selection
