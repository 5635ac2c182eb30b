// INFO-TRAVERSAL (paper §7.1, eq. 4): U_it(X) = alpha * U_ig(X) + (1 - alpha) * U_tr(X) per
// suggested pose X, with U_ig and U_tr as the info-gain and traversal-cost valuations compute
// them in the same update (alpha = 0.4 by default, the paper's "educated guess"). A target's
// value is its best candidate's.
//
// U_tr is known for every target; U_ig is evaluated, within info-gain's max_renders, for the
// targets of highest U_tr (the cheapest to reach), each with all its candidates. The others have
// U_ig = 0 and get (1 - alpha) * U_tr.
//
// Exact, without rendering every evaluated candidate: info-gain's pass gives each target's
// largest count N_t and the candidate c* that has it, so U_it(c*) is known; any other candidate c
// has N(c) <= N_t, and is rendered only when alpha * N_t / max N + (1 - alpha) * U_tr(c) could
// beat the target's best so far, and then only until its count can no longer do so.
//
// Thread safety: an instance is used by one thread at a time (it parallelizes internally).
#pragma once

#include <span>
#include <vector>

#include "vantage/view_selection/info_gain_valuation.hpp"
#include "vantage/view_selection/traversal_cost_valuation.hpp"

namespace vantage::view_selection {

class InfoTraversalValuation final : public Valuation {
 public:
  // Throws std::invalid_argument for invalid options (ValuationOptions::validate()).
  InfoTraversalValuation(const CameraIntrinsics& camera, const ValuationOptions& options);

  std::string_view name() const override { return "info-traversal"; }
  // Throws std::invalid_argument without input.mesh or input.plan_start.
  void evaluate(const ValuationInput& input, std::span<double> values) override;

  double alpha() const { return alpha_; }
  const InfoGainValuation& info_gain() const { return info_gain_; }
  const TraversalCostValuation& traversal_cost() const { return traversal_cost_; }

 private:
  double alpha_;
  InfoGainValuation info_gain_;
  TraversalCostValuation traversal_cost_;
  std::vector<double> target_traversal_;  // U_tr per target
  std::vector<double> negated_;           // -U_tr per target: the order of evaluation
  std::vector<std::uint32_t> order_;
  std::vector<double> traversal_;       // U_tr per candidate of the evaluated targets
  std::vector<std::uint8_t> feasible_;  // per candidate of the evaluated targets
  std::vector<std::uint8_t> render_;
  std::vector<InfoGainValuation::TargetBest> best_;
  std::vector<robot::CollisionSphere> spheres_;
};

}  // namespace vantage::view_selection
