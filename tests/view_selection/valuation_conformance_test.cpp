// What every registered valuation must do (DESIGN §10: one conformance test for every plugin),
// on a small realistic case (SIMENV1 partly mapped, its labeled mesh, the suggested poses):
// finite values in [0, 1] (every built-in is normalized so), the same values from two instances
// made with the same seed, and values that follow the targets when their order changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "small_world.hpp"
#include "vantage/view_selection/valuation.hpp"

namespace vantage::view_selection {
namespace {

using testing::small_world;

ValuationSetup setup(std::uint64_t seed) {
  return {seed, small_world().camera, {}};
}

std::vector<double> evaluate(Valuation& v, const ValuationInput& in) {
  std::vector<double> values(in.targets.size(), -1.0);
  v.evaluate(in, values);
  return values;
}

// The same case with the targets (and their candidate ranges) in another order.
struct Permuted {
  std::vector<std::uint32_t> order;  // new index -> old index
  std::vector<ViewTarget> targets;
  std::vector<CandidatePose> candidates;
  std::vector<std::uint32_t> candidate_begin;
};

Permuted permute(const testing::SmallWorld& w) {
  Permuted p;
  p.order.resize(w.targets.size());
  std::iota(p.order.begin(), p.order.end(), 0u);
  // Reversed, then odd positions first: no target keeps its index or its neighbours.
  std::reverse(p.order.begin(), p.order.end());
  std::stable_partition(p.order.begin(), p.order.end(), [](std::uint32_t i) { return i % 2; });
  p.candidate_begin.assign(1, 0);
  for (std::uint32_t n = 0; n < p.order.size(); ++n) {
    const std::uint32_t old = p.order[n];
    ViewTarget t = w.targets[old];
    t.id = n;
    p.targets.push_back(t);
    for (std::uint32_t c = w.candidate_begin[old]; c < w.candidate_begin[old + 1]; ++c) {
      CandidatePose pose = w.candidates[c];
      pose.target = n;
      p.candidates.push_back(pose);
    }
    p.candidate_begin.push_back(static_cast<std::uint32_t>(p.candidates.size()));
  }
  return p;
}

class ValuationConformanceTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Valuation> make(std::uint64_t seed = 11) {
    return ValuationRegistry::instance().create(GetParam(), setup(seed));
  }
};

TEST_P(ValuationConformanceTest, TheCaseIsRealistic) {
  const testing::SmallWorld& w = small_world();
  EXPECT_GT(w.targets.size(), 20u);
  EXPECT_GT(w.candidates.size(), 20 * w.targets.size());
  EXPECT_GT(w.mesh.count(mapping::TriangleLabel::kFrontier), 100u);
  EXPECT_EQ(make()->name(), GetParam());
}

TEST_P(ValuationConformanceTest, ValuesAreFiniteInTheUnitIntervalAndNotAllEqual) {
  const testing::SmallWorld& w = small_world();
  const std::vector<double> values = evaluate(*make(), w.input());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_TRUE(std::isfinite(values[i])) << "target " << i;
    EXPECT_GE(values[i], 0.0) << "target " << i;
    EXPECT_LE(values[i], 1.0) << "target " << i;
  }
  // A valuation that ranks nothing would make view selection try targets in list order.
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  EXPECT_LT(*lo, *hi);
}

TEST_P(ValuationConformanceTest, SameSeedSameValuesOverSeveralUpdates) {
  const testing::SmallWorld& w = small_world();
  auto a = make(), b = make();
  for (int update = 0; update < 2; ++update) {
    EXPECT_EQ(evaluate(*a, w.input()), evaluate(*b, w.input())) << "update " << update;
  }
}

TEST_P(ValuationConformanceTest, ValuesFollowTheTargetsWhenTheirOrderChanges) {
  const testing::SmallWorld& w = small_world();
  const Permuted p = permute(w);
  const std::vector<double> original = evaluate(*make(), w.input());
  const ValuationInput in{*w.map,        p.targets, p.candidates, p.candidate_begin,
                          w.T_W_C_start, *w.robot,  &w.mesh,      &w.start};
  const std::vector<double> permuted = evaluate(*make(), in);
  for (std::size_t n = 0; n < p.order.size(); ++n) {
    EXPECT_EQ(permuted[n], original[p.order[n]]) << "target " << p.order[n];
  }
}

TEST_P(ValuationConformanceTest, CountsItsEvaluations) {
  const testing::SmallWorld& w = small_world();
  auto v = make();
  (void)evaluate(*v, w.input());
  const ValuationStats& s = v->stats();
  EXPECT_EQ(s.evaluations, 1u);
  EXPECT_EQ(s.candidates, w.candidates.size());
  EXPECT_LE(s.candidates_scored, s.candidates);
  EXPECT_EQ(s.last_candidates_scored, s.candidates_scored);
}

// A valuation that values each target alone (ViewSelector then values it lazily) gives with
// value_of() exactly what evaluate() writes, and its bound holds at each target's nearest pose
// translation (a lower bound of the pose distance, eq. 1). Any other says so when asked.
TEST_P(ValuationConformanceTest, LazyValuesAreTheEvaluatedOnesUnderTheirBounds) {
  const testing::SmallWorld& w = small_world();
  auto v = make();
  const ValuationInput in = w.input();
  if (!v->values_targets_alone()) {
    EXPECT_THROW((void)v->value_of(in, 0), std::logic_error);
    return;
  }
  const std::vector<double> values = evaluate(*v, in);
  for (std::uint32_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(v->value_of(in, i), values[i]) << "target " << i;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::uint32_t c = w.candidate_begin[i]; c < w.candidate_begin[i + 1]; ++c) {
      nearest = std::min(
          nearest, (w.candidates[c].T_W_C.translation() - w.T_W_C_start.translation()).norm());
    }
    EXPECT_GE(v->value_bound(in, i, std::isfinite(nearest) ? nearest : 0.0), values[i])
        << "target " << i;
    EXPECT_GE(v->value_bound(in, i, 0.0), v->value_bound(in, i, 1.0)) << "target " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredValuation, ValuationConformanceTest,
                         ::testing::ValuesIn(ValuationRegistry::instance().names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace vantage::view_selection
