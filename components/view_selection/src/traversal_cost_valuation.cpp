#include "vantage/view_selection/traversal_cost_valuation.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace vantage::view_selection {

TraversalCostValuation::TraversalCostValuation(TraversalCostOptions options) : options_(options) {
  if (!(std::isfinite(options_.grid_cell_m) && options_.grid_cell_m > 0.0)) {
    throw std::invalid_argument("traversal-cost: grid_cell_m must be a positive length in m");
  }
  if (!(std::isfinite(options_.rotation_weight) && options_.rotation_weight >= 0.0)) {
    throw std::invalid_argument("traversal-cost: rotation_weight must be >= 0 m per rad");
  }
}

void TraversalCostValuation::prepare(const ValuationInput& input) {
  if (input.plan_start == nullptr) {
    throw std::invalid_argument("traversal-cost: the planning start configuration is required");
  }
  const double clearance = grid_clearance_m(input.robot, *input.plan_start, input.map, spheres_);
  if (!grid_ || grid_->config().clearance_m != clearance) {
    grid_.emplace(FreeSpaceGridConfig{options_.grid_cell_m, clearance});
  }
  grid_->compute_distances(input.map, input.T_W_C_start.translation());
}

double TraversalCostValuation::traversal_cost(const ValuationInput& input, std::uint32_t c) const {
  const Isometry3& T = input.candidates[c].T_W_C;
  const double length = grid_->path_length_to(T.translation());
  if (!std::isfinite(length)) return length;
  return length + options_.rotation_weight *
                      rotation_angle_rad(input.T_W_C_start.linear(), Mat3(T.linear()));
}

double TraversalCostValuation::candidate_value(const ValuationInput& input, std::uint32_t c,
                                               std::vector<robot::CollisionSphere>& scratch) const {
  const double d = traversal_cost(input, c);
  return std::isfinite(d) && candidate_feasible(input, c, scratch) ? std::exp(-d) : 0.0;
}

double TraversalCostValuation::target_value(const ValuationInput& input, std::uint32_t t,
                                            std::vector<robot::CollisionSphere>& scratch,
                                            std::vector<std::pair<double, std::uint32_t>>& by_cost,
                                            std::size_t& reached) const {
  by_cost.clear();
  for (std::uint32_t c = input.candidate_begin[t]; c < input.candidate_begin[t + 1]; ++c) {
    const double d = traversal_cost(input, c);
    if (std::isfinite(d)) by_cost.emplace_back(d, c);
  }
  reached = by_cost.size();
  std::sort(by_cost.begin(), by_cost.end());
  for (const auto& [d, c] : by_cost) {
    if (candidate_feasible(input, c, scratch)) return std::exp(-d);
  }
  return 0.0;
}

void TraversalCostValuation::evaluate(const ValuationInput& input, std::span<double> values) {
  prepare(input);
  struct Scratch {
    std::vector<robot::CollisionSphere> spheres;
    std::vector<std::pair<double, std::uint32_t>> by_cost;
  };
  tbb::enumerable_thread_specific<Scratch> scratch;
  const std::size_t reached = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, input.targets.size(), 16), std::size_t{0},
      [&](const tbb::blocked_range<std::size_t>& range, std::size_t sum) {
        Scratch& s = scratch.local();
        for (std::size_t t = range.begin(); t < range.end(); ++t) {
          std::size_t n = 0;
          values[t] = target_value(input, static_cast<std::uint32_t>(t), s.spheres, s.by_cost, n);
          sum += n;
        }
        return sum;
      },
      std::plus<>());
  count_evaluation(input.candidates.size(), reached);
}

}  // namespace vantage::view_selection
