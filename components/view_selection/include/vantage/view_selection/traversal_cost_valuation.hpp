// TRAVERSAL-COST (paper §7.1, eq. 3): U_tr(X) = e^{-D_t(X)}, where D_t is the approximate cost of
// travelling from the camera pose at the start of planning to the suggested pose X, in
// meter-equivalents: the shortest path through a coarse grid over known-free space
// (FreeSpaceGrid: cell grid_cell_m, clearance the radius of the robot's largest collision
// sphere at the start) plus rotation_weight times the angle between the two rotations. As in the
// paper, every grid node carries the start rotation, so the rotation is paid on the edge that
// reaches X. Single-source Dijkstra from the start (the paper computed all pairs; only these
// distances are used). Candidates that fail static reachability or the collision check, or that
// no path reaches, get 0. A target's value is its best candidate's.
//
// Cost: one grid search per update (cell validity cached across updates, invalidated where the
// map changed), a few lookups per candidate, and collision checks only until a target's value is
// known: its candidates are checked in increasing D_t and the first feasible one gives the value.
// Thread safety: an instance is used by one thread at a time (it parallelizes internally);
// traversal_cost() and target_value() are const and may run concurrently after prepare().
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "vantage/view_selection/free_space_grid.hpp"
#include "vantage/view_selection/valuation.hpp"

namespace vantage::view_selection {

class TraversalCostValuation final : public Valuation {
 public:
  // Throws std::invalid_argument for a non-positive cell or a negative rotation weight.
  explicit TraversalCostValuation(TraversalCostOptions options = {});

  std::string_view name() const override { return "traversal-cost"; }
  // Throws std::invalid_argument without input.plan_start.
  void evaluate(const ValuationInput& input, std::span<double> values) override;

  // Searches the grid from the camera position at the start of planning (once per update,
  // before the queries below). Throws std::invalid_argument without input.plan_start.
  void prepare(const ValuationInput& input);
  // D_t of candidate c in meter-equivalents (+infinity when no path reaches it); no collision
  // check.
  double traversal_cost(const ValuationInput& input, std::uint32_t c) const;
  // U_tr of a candidate: e^{-D_t} when it is feasible (candidate_feasible()) and reached, else 0.
  double candidate_value(const ValuationInput& input, std::uint32_t c,
                         std::vector<robot::CollisionSphere>& scratch) const;
  // U_tr of target t: the best candidate_value() of its candidates. `reached` counts its
  // candidates that a path reaches.
  double target_value(const ValuationInput& input, std::uint32_t t,
                      std::vector<robot::CollisionSphere>& scratch,
                      std::vector<std::pair<double, std::uint32_t>>& by_cost,
                      std::size_t& reached) const;

  const TraversalCostOptions& options() const { return options_; }
  // The grid of the last update (nullopt before the first).
  const std::optional<FreeSpaceGrid>& grid() const { return grid_; }

 private:
  TraversalCostOptions options_;
  std::optional<FreeSpaceGrid> grid_;  // made on first use: its clearance is the robot's
  std::vector<robot::CollisionSphere> spheres_;
};

}  // namespace vantage::view_selection
