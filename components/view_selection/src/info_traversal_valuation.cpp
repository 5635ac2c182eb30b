#include "vantage/view_selection/info_traversal_valuation.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace vantage::view_selection {

namespace {

const ValuationOptions& validated(const ValuationOptions& options) {
  options.validate();
  return options;
}

}  // namespace

InfoTraversalValuation::InfoTraversalValuation(const CameraIntrinsics& camera,
                                               const ValuationOptions& options)
    : alpha_(validated(options).info_traversal_alpha),
      info_gain_(camera, options.info_gain),
      traversal_cost_(options.traversal_cost) {}

void InfoTraversalValuation::evaluate(const ValuationInput& input, std::span<double> values) {
  const std::size_t targets = input.targets.size();
  traversal_cost_.prepare(input);
  target_traversal_.resize(targets);
  tbb::enumerable_thread_specific<
      std::pair<std::vector<robot::CollisionSphere>, std::vector<std::pair<double, std::uint32_t>>>>
      scratch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, targets, 16),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      auto& [spheres, by_cost] = scratch.local();
                      for (std::size_t t = range.begin(); t < range.end(); ++t) {
                        std::size_t reached = 0;
                        target_traversal_[t] = traversal_cost_.target_value(
                            input, static_cast<std::uint32_t>(t), spheres, by_cost, reached);
                      }
                    });
  // Info gain for the cheapest targets to reach: U_tr of each of their candidates, then renders.
  negated_.resize(targets);
  for (std::size_t t = 0; t < targets; ++t) negated_[t] = -target_traversal_[t];
  order_targets(input, negated_, order_);
  traversal_.assign(input.candidates.size(), 0.0);
  feasible_.assign(input.candidates.size(), 0);
  const bool feasible_only = info_gain_.options().feasible_only;
  const std::size_t taken = info_gain_.take_targets(
      input, order_,
      [&](std::uint32_t c) {
        feasible_[c] = candidate_feasible(input, c, spheres_);
        const double d = traversal_cost_.traversal_cost(input, c);
        traversal_[c] = feasible_[c] && std::isfinite(d) ? std::exp(-d) : 0.0;
        return !feasible_only || feasible_[c];
      },
      render_);
  info_gain_.best_per_target(input, render_, best_);
  std::uint32_t max_pixels = 0;
  for (const auto& b : best_) max_pixels = std::max(max_pixels, b.pixels);
  const double a = alpha_, m = max_pixels;
  for (std::size_t k = taken; k < targets; ++k) {
    values[order_[k]] = (1.0 - a) * target_traversal_[order_[k]];
  }
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, taken, 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t k = range.begin(); k < range.end(); ++k) {
          const std::uint32_t t = order_[k];
          const InfoGainValuation::TargetBest& b = best_[t];
          const double ig_best = max_pixels == 0 ? 0.0 : b.pixels / m;  // U_ig(c) <= this
          double best = 0.0;
          if (b.candidate != InfoGainValuation::kNoCandidate) {
            best = a * ig_best + (1.0 - a) * traversal_[b.candidate];
          }
          for (std::uint32_t c = input.candidate_begin[t]; c < input.candidate_begin[t + 1]; ++c) {
            if (c == b.candidate) continue;
            const double base = (1.0 - a) * traversal_[c];
            // Not rendered (or nothing to see): U_ig = 0.
            if (!render_[c] || b.pixels == 0 || a == 0.0) {
              best = std::max(best, base);
              continue;
            }
            if (base + a * ig_best <= best) continue;  // cannot win even with N_t pixels
            // It wins with N(c) > (best - base) * m / a pixels; ask the render for a little less,
            // so that rounding never drops a winner.
            const double need = (best - base) * m / a;
            const std::int64_t need_more_than =
                need < 0.0 ? -1 : static_cast<std::int64_t>(std::floor(need * (1.0 - 1e-12))) - 1;
            const std::int64_t n =
                info_gain_.frontier_pixels(input.candidates[c].T_W_C, need_more_than);
            if (n > need_more_than) best = std::max(best, base + a * (n / m));
          }
          values[t] = best;
        }
      });
  count_evaluation(input.candidates.size(),
                   static_cast<std::size_t>(std::count(render_.begin(), render_.end(), 1)));
}

}  // namespace vantage::view_selection
