#include "vantage/view_selection/info_traversal_valuation.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "small_world.hpp"
#include "valuation_test_util.hpp"

namespace vantage::view_selection {
namespace {

using testing::small_world;

std::vector<double> evaluate(Valuation& v) {
  std::vector<double> values(small_world().targets.size(), -1.0);
  v.evaluate(small_world().input(), values);
  return values;
}

ValuationOptions with_alpha(double alpha, int max_renders = 400) {
  ValuationOptions o;
  o.info_traversal_alpha = alpha;
  o.info_gain.max_renders = max_renders;
  return o;
}

// The slow reference: eq. 4 per pose with every feasible candidate rendered in full.
TEST(InfoTraversalValuationTest, MatchesEq4EvaluatedOnEveryPose) {
  const testing::SmallWorld& w = small_world();
  const double alpha = 0.4;
  InfoTraversalValuation fast(w.camera, with_alpha(alpha, 0));  // every candidate evaluated
  const std::vector<double> values = evaluate(fast);

  const std::vector<std::uint8_t> feasible = testing::feasibility(w.input());
  std::vector<double> u_tr(w.candidates.size());
  TraversalCostValuation traversal;
  traversal.prepare(w.input());
  std::vector<robot::CollisionSphere> scratch;
  for (std::uint32_t c = 0; c < w.candidates.size(); ++c) {
    u_tr[c] = traversal.candidate_value(w.input(), c, scratch);
  }
  InfoGainValuation info(w.camera);
  std::vector<InfoGainValuation::TargetBest> best;
  info.best_per_target(w.input(), feasible, best);  // brings the scene up to the mesh
  std::vector<double> n(w.candidates.size(), 0.0);
  double max_n = 0.0;
  for (std::size_t c = 0; c < w.candidates.size(); ++c) {
    if (feasible[c]) n[c] = static_cast<double>(info.frontier_pixels(w.candidates[c].T_W_C));
    max_n = std::max(max_n, n[c]);
  }
  ASSERT_GT(max_n, 0.0);
  std::size_t differing_best = 0;  // targets whose best pose is not their most informative one
  for (std::size_t t = 0; t < w.targets.size(); ++t) {
    double expected = 0.0;
    std::uint32_t arg = 0;
    for (std::uint32_t c = w.candidate_begin[t]; c < w.candidate_begin[t + 1]; ++c) {
      const double u = alpha * n[c] / max_n + (1.0 - alpha) * u_tr[c];
      if (u > expected) {
        expected = u;
        arg = c;
      }
    }
    EXPECT_NEAR(values[t], expected, 1e-12) << "target " << t;
    differing_best += best[t].candidate != InfoGainValuation::kNoCandidate && expected > 0.0 &&
                      arg != best[t].candidate;
  }
  // The case exercises the pruning: for some targets another pose than the most informative wins.
  EXPECT_GT(differing_best, 0u);
  // ... and the pruning saves renders: fewer rays than one full image per feasible pose.
  const auto k = fast.info_gain().render_camera();
  EXPECT_LT(fast.info_gain().rays(),
            static_cast<std::uint64_t>(std::count(feasible.begin(), feasible.end(), 1)) *
                k.pixel_count());
}

TEST(InfoTraversalValuationTest, UnevaluatedTargetsGetTheirTraversalTerm) {
  const testing::SmallWorld& w = small_world();
  InfoTraversalValuation budget(w.camera, with_alpha(0.4, 100));
  const std::vector<double> values = evaluate(budget);
  TraversalCostValuation traversal;
  const std::vector<double> u_tr = evaluate(traversal);
  std::size_t with_info = 0;
  for (std::size_t t = 0; t < values.size(); ++t) {
    EXPECT_GE(values[t], 0.6 * u_tr[t] - 1e-15) << "target " << t;
    EXPECT_LE(values[t], 0.4 + 0.6 * u_tr[t] + 1e-15) << "target " << t;
    with_info += values[t] > 0.6 * u_tr[t] + 1e-12;
  }
  EXPECT_GT(with_info, 0u);
  EXPECT_LT(with_info, values.size() / 2);  // within a budget of ~100 renders
  EXPECT_GE(budget.stats().last_candidates_scored, 100u);
  EXPECT_LT(budget.stats().last_candidates_scored, 100u + 28u);
}

TEST(InfoTraversalValuationTest, AlphaZeroIsTraversalCost) {
  const testing::SmallWorld& w = small_world();
  InfoTraversalValuation only_traversal(w.camera, with_alpha(0.0));
  TraversalCostValuation traversal;
  EXPECT_EQ(evaluate(only_traversal), evaluate(traversal));
  EXPECT_DOUBLE_EQ(InfoTraversalValuation(w.camera, {}).alpha(), 0.4);
  EXPECT_THROW(InfoTraversalValuation(w.camera, with_alpha(1.5)), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::view_selection
