#include "vantage/view_selection/tour.hpp"

#include <algorithm>
#include <limits>

namespace vantage::view_selection {

namespace {

// An improvement must beat rounding noise, or 2-opt could cycle between equal tours.
constexpr double kMinGain = 1e-9;

// Path 0 -> order... as node sequence.
std::vector<std::uint32_t> with_start(std::span<const std::uint32_t> order) {
  std::vector<std::uint32_t> s{0};
  s.insert(s.end(), order.begin(), order.end());
  return s;
}

// One pass of 2-opt over s (s[0] fixed); true when a move was applied.
bool two_opt_pass(const TourCosts& c, std::vector<std::uint32_t>& s) {
  const std::size_t m = s.size() - 1;  // last index
  if (m < 2) return false;
  // F[k]: cost of s[0..k] forward; B[k]: of the same edges walked backward.
  std::vector<double> F(s.size(), 0.0), B(s.size(), 0.0);
  for (std::size_t k = 1; k <= m; ++k) {
    F[k] = F[k - 1] + c.at(s[k - 1], s[k]);
    B[k] = B[k - 1] + c.at(s[k], s[k - 1]);
  }
  double best = -kMinGain;
  std::size_t bi = 0, bj = 0;
  for (std::size_t i = 1; i < m; ++i) {
    for (std::size_t j = i + 1; j <= m; ++j) {
      const double tail_old = j < m ? c.at(s[j], s[j + 1]) : 0.0;
      const double tail_new = j < m ? c.at(s[i], s[j + 1]) : 0.0;
      const double delta = c.at(s[i - 1], s[j]) + (B[j] - B[i]) + tail_new -
                           (c.at(s[i - 1], s[i]) + (F[j] - F[i]) + tail_old);
      if (delta < best) {
        best = delta;
        bi = i;
        bj = j;
      }
    }
  }
  if (bj == 0) return false;
  std::reverse(s.begin() + static_cast<std::ptrdiff_t>(bi),
               s.begin() + static_cast<std::ptrdiff_t>(bj) + 1);
  return true;
}

// One pass of Or-opt: the best move of a run s[i..i+L-1] (L = 1..3, orientation kept) to
// between s[p] and s[p+1] (or to the end); true when a move was applied.
bool or_opt_pass(const TourCosts& c, std::vector<std::uint32_t>& s) {
  const std::size_t m = s.size() - 1;
  if (m < 2) return false;
  double best = -kMinGain;
  std::size_t bi = 0, bl = 0, bp = 0;
  for (std::size_t len = 1; len <= 3; ++len) {
    for (std::size_t i = 1; i + len - 1 <= m; ++i) {
      const std::size_t e = i + len - 1;  // last index of the run
      const double removed_gain = c.at(s[i - 1], s[i]) + (e < m ? c.at(s[e], s[e + 1]) : 0.0) -
                                  (e < m ? c.at(s[i - 1], s[e + 1]) : 0.0);
      for (std::size_t p = 0; p <= m; ++p) {
        if (p + 1 >= i && p <= e) continue;  // inside the run or right before it: no move
        const double insert_cost = c.at(s[p], s[i]) + (p < m ? c.at(s[e], s[p + 1]) : 0.0) -
                                   (p < m ? c.at(s[p], s[p + 1]) : 0.0);
        const double delta = insert_cost - removed_gain;
        if (delta < best) {
          best = delta;
          bi = i;
          bl = len;
          bp = p;
        }
      }
    }
  }
  if (bl == 0) return false;
  std::vector<std::uint32_t> run(s.begin() + static_cast<std::ptrdiff_t>(bi),
                                 s.begin() + static_cast<std::ptrdiff_t>(bi + bl));
  std::vector<std::uint32_t> rest;
  std::size_t insert_at = 0;
  for (std::size_t k = 0; k <= m; ++k) {
    if (k >= bi && k < bi + bl) continue;
    rest.push_back(s[k]);
    if (k == bp) insert_at = rest.size();
  }
  rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(insert_at), run.begin(), run.end());
  s = std::move(rest);
  return true;
}

std::vector<std::uint32_t> nearest_neighbour(const TourCosts& c) {
  std::vector<bool> used(c.n, false);
  std::vector<std::uint32_t> order;
  std::uint32_t at = 0;
  used[0] = true;
  for (std::size_t k = 1; k < c.n; ++k) {
    std::uint32_t next = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::uint32_t j = 1; j < c.n; ++j) {
      if (!used[j] && c.at(at, j) < best) {
        best = c.at(at, j);
        next = j;
      }
    }
    used[next] = true;
    order.push_back(next);
    at = next;
  }
  return order;
}

// `previous` restricted to 1..n-1, then the missing nodes each inserted where it costs least.
std::vector<std::uint32_t> repaired(const TourCosts& c, std::span<const std::uint32_t> previous) {
  std::vector<bool> present(c.n, false);
  std::vector<std::uint32_t> s{0};
  for (std::uint32_t v : previous) {
    if (v == 0 || v >= c.n || present[v]) continue;
    present[v] = true;
    s.push_back(v);
  }
  for (std::uint32_t v = 1; v < c.n; ++v) {
    if (present[v]) continue;
    std::size_t best_at = s.size();
    double best = c.at(s.back(), v);  // at the end
    for (std::size_t p = 0; p + 1 < s.size(); ++p) {
      const double d = c.at(s[p], v) + c.at(v, s[p + 1]) - c.at(s[p], s[p + 1]);
      if (d < best) {
        best = d;
        best_at = p + 1;
      }
    }
    s.insert(s.begin() + static_cast<std::ptrdiff_t>(best_at), v);
  }
  return {s.begin() + 1, s.end()};
}

}  // namespace

double tour_cost(const TourCosts& costs, std::span<const std::uint32_t> order) {
  double sum = 0.0;
  std::uint32_t at = 0;
  for (std::uint32_t v : order) {
    sum += costs.at(at, v);
    at = v;
  }
  return sum;
}

void improve_tour(const TourCosts& costs, std::vector<std::uint32_t>& order, int max_passes) {
  std::vector<std::uint32_t> s = with_start(order);
  for (int pass = 0; pass < max_passes; ++pass) {
    const bool moved_2opt = two_opt_pass(costs, s);
    const bool moved_or = or_opt_pass(costs, s);
    if (!moved_2opt && !moved_or) break;
  }
  order.assign(s.begin() + 1, s.end());
}

std::vector<std::uint32_t> plan_tour(const TourCosts& costs,
                                     std::span<const std::uint32_t> previous) {
  if (costs.n <= 1) return {};
  std::vector<std::uint32_t> best = nearest_neighbour(costs);
  improve_tour(costs, best);
  double best_cost = tour_cost(costs, best);
  const auto consider = [&](std::vector<std::uint32_t> order) {
    improve_tour(costs, order);
    const double cost = tour_cost(costs, order);
    if (cost < best_cost - kMinGain) {
      best = std::move(order);
      best_cost = cost;
    }
  };
  if (!previous.empty()) consider(repaired(costs, previous));
  consider(repaired(costs, {}));  // cheapest insertion from scratch
  // Iterated local search: a double-bridge kick (segments A B C -> B A C after the start, a move
  // 2-opt and Or-opt cannot undo in one step), then local search; kept when cheaper. The kicks
  // come from a fixed-seed generator, so the tour depends on the costs alone.
  const std::size_t m = best.size();
  if (m >= 4) {
    std::uint64_t state = 0x9E3779B97F4A7C15ull ^ m;
    const auto next = [&](std::size_t bound) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<std::size_t>((state >> 33) % bound);
    };
    const int kicks = static_cast<int>(std::clamp<std::size_t>(4000 / (m * m), 8, 100));
    for (int k = 0; k < kicks; ++k) {
      std::size_t cut[3] = {next(m), next(m), next(m)};
      std::sort(cut, cut + 3);
      if (cut[0] == cut[1] || cut[1] == cut[2]) continue;
      std::vector<std::uint32_t> order(best.begin(), best.begin() + cut[0]);
      order.insert(order.end(), best.begin() + cut[1], best.begin() + cut[2]);
      order.insert(order.end(), best.begin() + cut[0], best.begin() + cut[1]);
      order.insert(order.end(), best.begin() + cut[2], best.end());
      consider(std::move(order));
    }
  }
  return best;
}

}  // namespace vantage::view_selection
