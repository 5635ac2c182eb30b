// The order in which to visit frontier clusters: an open tour from the robot (node 0) through
// every other node of an asymmetric cost matrix, ending anywhere (an asymmetric travelling
// salesman path). No TSP solver is packaged in Debian, so this is a constructive heuristic
// (nearest neighbour, and the previous tour with new nodes put where they cost least) improved by
// 2-opt (segment reversal, which changes the cost of the edges inside it when the matrix is
// asymmetric) and Or-opt (moving runs of 1-3 nodes) to a local optimum, then iterated local
// search (double-bridge kicks from a fixed-seed generator). tour_test measures it against brute
// force.
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace vantage::view_selection {

// n x n costs, row-major: at(i, j) is the cost of going from node i to node j. Finite, >= 0.
struct TourCosts {
  std::size_t n = 0;
  std::vector<double> cost;
  double at(std::uint32_t i, std::uint32_t j) const { return cost[i * n + j]; }
};

// The cost of the path 0 -> order[0] -> order[1] -> ... (order: the nodes 1..n-1, each once).
double tour_cost(const TourCosts& costs, std::span<const std::uint32_t> order);

// 2-opt and Or-opt moves on `order` until none improves it (or max_passes passes).
void improve_tour(const TourCosts& costs, std::vector<std::uint32_t>& order, int max_passes = 50);

// A good order of the nodes 1..n-1. `previous`: an earlier tour's order, refined instead of
// recomputed (nodes >= n are dropped, missing ones inserted where they cost least); the best of
// it, the nearest-neighbour and the cheapest-insertion tours, each improved and then kicked, is
// returned. Deterministic. Cost: O(n^2) per local-search pass; about 4000 / n^2 kicks (8-100).
std::vector<std::uint32_t> plan_tour(const TourCosts& costs,
                                     std::span<const std::uint32_t> previous = {});

}  // namespace vantage::view_selection
