#include "vantage/view_selection/tour.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "vantage/common/geometry.hpp"

namespace vantage::view_selection {
namespace {

double brute_force(const TourCosts& c) {
  std::vector<std::uint32_t> order(c.n - 1);
  std::iota(order.begin(), order.end(), 1u);
  double best = tour_cost(c, order);
  while (std::next_permutation(order.begin(), order.end()))
    best = std::min(best, tour_cost(c, order));
  return best;
}

bool is_permutation_of_nodes(const TourCosts& c, std::vector<std::uint32_t> order) {
  std::sort(order.begin(), order.end());
  std::vector<std::uint32_t> all(c.n - 1);
  std::iota(all.begin(), all.end(), 1u);
  return order == all;
}

// Points in a 10 m square, each with a heading; cost = distance + 0.5 * heading change, and a
// random detour factor per ordered pair (walls make paths asymmetric in neither direction, but
// the start's heading does: the instance is asymmetric).
TourCosts random_instance(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(0.0, 10.0), heading(-3.14159, 3.14159), detour(1.0, 1.6);
  std::vector<Vec3> p(n);
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = Vec3(u(rng), u(rng), 0.0);
    h[i] = heading(rng);
  }
  TourCosts c{n, std::vector<double>(n * n, 0.0)};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const double turn = std::abs(std::remainder(h[j] - h[i], 2 * 3.14159265358979));
      c.cost[i * n + j] = (p[i] - p[j]).norm() * detour(rng) + 0.5 * turn;
    }
  return c;
}

TEST(TourTest, CostOfAPathSumsItsEdgesFromTheStart) {
  TourCosts c{3, {0, 1, 5, 9, 0, 2, 9, 3, 0}};
  const std::vector<std::uint32_t> a{1, 2}, b{2, 1};
  EXPECT_DOUBLE_EQ(tour_cost(c, a), 1 + 2);
  EXPECT_DOUBLE_EQ(tour_cost(c, b), 5 + 3);
  EXPECT_EQ(plan_tour(c), a);
}

TEST(TourTest, WithinFivePercentOfOptimalOnSmallInstances) {
  std::mt19937 rng(3);
  double worst = 1.0;
  for (int instance = 0; instance < 150; ++instance) {
    const std::size_t n = 3 + instance % 8;  // 2 .. 9 clusters after the start
    const TourCosts c = random_instance(rng, n);
    const std::vector<std::uint32_t> order = plan_tour(c);
    ASSERT_TRUE(is_permutation_of_nodes(c, order));
    const double ratio = tour_cost(c, order) / brute_force(c);
    worst = std::max(worst, ratio);
    EXPECT_LE(ratio, 1.05) << "instance " << instance << ", " << n - 1 << " clusters";
  }
  RecordProperty("worst_ratio_to_optimal", std::to_string(worst));
}

TEST(TourTest, RefiningAPreviousTourDropsMissingNodesAndInsertsNewOnes) {
  std::mt19937 rng(5);
  const TourCosts c = random_instance(rng, 9);
  const std::vector<std::uint32_t> previous{3, 12, 1, 3, 7};  // 12 is gone, 3 repeats
  const std::vector<std::uint32_t> order = plan_tour(c, previous);
  EXPECT_TRUE(is_permutation_of_nodes(c, order));
  EXPECT_LE(tour_cost(c, order), tour_cost(c, plan_tour(c)) + 1e-9);
}

TEST(TourTest, ImprovingNeverMakesATourDearer) {
  std::mt19937 rng(9);
  for (int instance = 0; instance < 40; ++instance) {
    const TourCosts c = random_instance(rng, 12);
    std::vector<std::uint32_t> order(c.n - 1);
    std::iota(order.begin(), order.end(), 1u);
    std::shuffle(order.begin(), order.end(), rng);
    const double before = tour_cost(c, order);
    improve_tour(c, order);
    EXPECT_TRUE(is_permutation_of_nodes(c, order));
    EXPECT_LE(tour_cost(c, order), before + 1e-9);
  }
}

TEST(TourTest, FrontierLeftBehindIsVisitedFirstNotLast) {
  // Start at 0, clusters at 1, -1.1, 2, 3, 4 (m): nearest-first goes 1, 2, 3, 4 and back to -1.1
  // (9.1 m); the tour takes -1.1 first (6.2 m).
  const std::vector<double> x{0.0, 1.0, -1.1, 2.0, 3.0, 4.0};
  TourCosts c{x.size(), std::vector<double>(x.size() * x.size(), 0.0)};
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j) c.cost[i * x.size() + j] = std::abs(x[i] - x[j]);
  const std::vector<std::uint32_t> expected{2, 1, 3, 4, 5};
  EXPECT_EQ(plan_tour(c), expected);
  EXPECT_NEAR(tour_cost(c, expected), 6.2, 1e-12);
}

TEST(TourTest, DegenerateSizes) {
  EXPECT_TRUE(plan_tour(TourCosts{1, {0.0}}).empty());
  EXPECT_EQ(plan_tour(TourCosts{2, {0.0, 1.0, 1.0, 0.0}}), std::vector<std::uint32_t>{1});
}

}  // namespace
}  // namespace vantage::view_selection
