#include "vantage/view_selection/global_tour_valuation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vantage::view_selection {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool lexicographically_less(const Vec3& a, const Vec3& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

}  // namespace

GlobalTourValuation::GlobalTourValuation(GlobalTourOptions options)
    : options_(options),
      clusters_(FrontierClustersConfig{options.cluster_cell_m, options.cluster_max_extent_m}) {
  ValuationOptions all;
  all.global_tour = options_;
  all.validate();
}

void GlobalTourValuation::prepare_grid(const ValuationInput& input) {
  const double clearance = grid_clearance_m(input.robot, *input.plan_start, input.map, spheres_);
  if (!grid_ || grid_->config().clearance_m != clearance) {
    grid_.emplace(FreeSpaceGridConfig{options_.grid_cell_m, clearance});
    rows_.clear();
  }
}

void GlobalTourValuation::evaluate(const ValuationInput& input, std::span<double> values) {
  if (input.plan_start == nullptr) {
    throw std::invalid_argument("global-tour: the planning start configuration is required");
  }
  ++evaluations_;
  stats_ = {};
  // The direction of travel: from the last evaluation's planning start to this one, once it has
  // moved a centimetre (the start stands still while a plan is being extended or refused).
  const Vec3 start_W = input.T_W_C_start.translation();
  if (!last_start_W_) {
    last_start_W_ = start_W;
  } else if (const Vec3 step = start_W - *last_start_W_; step.norm() >= 0.01) {
    heading_W_ = step.normalized();
    last_start_W_ = start_W;
  }
  prepare_grid(input);
  clusters_.update(input.targets);
  const std::vector<FrontierCluster>& clusters = clusters_.clusters();
  const std::span<const std::uint32_t> cluster_of = clusters_.cluster_of_target();
  const std::size_t K = clusters.size();
  stats_.clusters = K;

  // Each cluster's targets, nearest its centroid first (ties by position: order-independent).
  std::vector<std::vector<std::uint32_t>> members(K);
  for (std::uint32_t t = 0; t < input.targets.size(); ++t) members[cluster_of[t]].push_back(t);
  for (std::size_t k = 0; k < K; ++k) {
    const Vec3& c = clusters[k].centroid_W;
    std::sort(members[k].begin(), members[k].end(), [&](std::uint32_t a, std::uint32_t b) {
      const Vec3 &pa = input.targets[a].position_W, &pb = input.targets[b].position_W;
      const double da = (pa - c).squaredNorm(), db = (pb - c).squaredNorm();
      return da != db ? da < db : lexicographically_less(pa, pb);
    });
  }

  // 2. Viewpoints: the shortest feasible path from the start among the first targets' candidates.
  grid_->compute_distances(input.map, input.T_W_C_start.translation());
  std::vector<std::optional<std::uint32_t>> viewpoint(K);
  std::vector<double> start_length(K, kInf);
  std::size_t scored = 0;
  for (std::size_t k = 0; k < K; ++k) {
    const std::size_t n = std::min<std::size_t>(members[k].size(), options_.viewpoint_targets);
    std::vector<std::pair<double, std::uint32_t>> by_length;
    for (std::size_t m = 0; m < n; ++m) {
      const std::uint32_t t = members[k][m];
      for (std::uint32_t c = input.candidate_begin[t]; c < input.candidate_begin[t + 1]; ++c) {
        const double length = grid_->path_length_to(input.candidates[c].T_W_C.translation());
        if (std::isfinite(length)) by_length.emplace_back(length, c);
      }
    }
    scored += by_length.size();
    std::stable_sort(by_length.begin(), by_length.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [length, c] : by_length) {
      if (candidate_feasible(input, c, spheres_)) {
        viewpoint[k] = c;
        start_length[k] = length;
        break;
      }
    }
  }

  // 3. Rows of path lengths between viewpoints: new or moved viewpoints first, then the oldest.
  std::vector<std::uint32_t> in_tour;  // cluster indices with a viewpoint
  for (std::uint32_t k = 0; k < K; ++k)
    if (viewpoint[k]) in_tour.push_back(k);
  stats_.clusters_in_tour = in_tour.size();
  const auto vp_position = [&](std::uint32_t k) -> Vec3 {
    return input.candidates[*viewpoint[k]].T_W_C.translation();
  };
  {
    std::unordered_map<std::uint64_t, Row> kept;
    for (std::uint32_t k : in_tour) {
      const auto it = rows_.find(clusters[k].id);
      if (it != rows_.end() &&
          (it->second.source_W - vp_position(k)).norm() <= options_.grid_cell_m)
        kept.emplace(it->first, std::move(it->second));
    }
    rows_ = std::move(kept);
  }
  std::vector<std::uint32_t> to_search;
  for (std::uint32_t k : in_tour)
    if (!rows_.contains(clusters[k].id)) to_search.push_back(k);
  std::vector<std::uint32_t> stale;
  for (std::uint32_t k : in_tour)
    if (rows_.contains(clusters[k].id)) stale.push_back(k);
  std::stable_sort(stale.begin(), stale.end(), [&](std::uint32_t a, std::uint32_t b) {
    return rows_.at(clusters[a].id).searched_at < rows_.at(clusters[b].id).searched_at;
  });
  to_search.insert(to_search.end(), stale.begin(), stale.end());
  const std::size_t budget =
      std::min<std::size_t>(to_search.size(), options_.max_searches_per_update);
  for (std::size_t s = 0; s < budget; ++s) {
    const std::uint32_t k = to_search[s];
    grid_->compute_distances(input.map, vp_position(k));
    Row row;
    row.source_W = vp_position(k);
    row.searched_at = evaluations_;
    for (std::uint32_t j : in_tour) {
      if (j != k) row.length_m[clusters[j].id] = grid_->path_length_to(vp_position(j));
    }
    rows_[clusters[k].id] = std::move(row);
  }
  stats_.searches = budget;

  // The cost matrix: node 0 the start, node i + 1 the cluster in_tour[i].
  const std::size_t n = in_tour.size() + 1;
  TourCosts costs{n, std::vector<double>(n * n, 0.0)};
  const double w = options_.rotation_weight;
  const auto R = [&](std::uint32_t k) -> Mat3 {
    return input.candidates[*viewpoint[k]].T_W_C.linear();
  };
  const auto between = [&](std::uint32_t a, std::uint32_t b) {
    const auto ra = rows_.find(clusters[a].id), rb = rows_.find(clusters[b].id);
    double length = kInf;
    bool searched = false;
    if (ra != rows_.end()) {
      if (const auto it = ra->second.length_m.find(clusters[b].id);
          it != ra->second.length_m.end()) {
        length = it->second;
        searched = true;
      }
    }
    if (!searched && rb != rows_.end()) {
      if (const auto it = rb->second.length_m.find(clusters[a].id);
          it != rb->second.length_m.end()) {
        length = it->second;
        searched = true;
      }
    }
    if (!searched) {
      // Not searched yet: a lower bound. The straight line, or, by the triangle inequality on
      // the start's exact row, |d(start, a) - d(start, b)|: a cluster behind a wall that the
      // start reaches only through a doorway is that much farther (ALT's landmark bound).
      ++stats_.unsearched_pairs;
      length = std::max((vp_position(a) - vp_position(b)).norm(),
                        std::abs(start_length[a] - start_length[b]));
    }
    // Both are reachable from the start: never dearer than going through it.
    return std::min(length, start_length[a] + start_length[b]);
  };
  const auto heading_change_rad = [&](std::uint32_t a) {
    const Vec3 to = vp_position(a) - start_W;
    if (!heading_W_ || to.norm() < 1e-9) return 0.0;
    return std::acos(std::clamp(heading_W_->dot(to.normalized()), -1.0, 1.0));
  };
  for (std::size_t i = 0; i < in_tour.size(); ++i) {
    const std::uint32_t a = in_tour[i];
    costs.cost[i + 1] = start_length[a] + w * rotation_angle_rad(input.T_W_C_start.linear(), R(a)) +
                        options_.heading_change_weight * heading_change_rad(a);
    costs.cost[(i + 1) * n] = 0.0;  // the tour is open: nothing returns to the start
    for (std::size_t j = 0; j < in_tour.size(); ++j) {
      if (i == j) continue;
      const std::uint32_t b = in_tour[j];
      costs.cost[(i + 1) * n + j + 1] = between(a, b) + w * rotation_angle_rad(R(a), R(b));
    }
  }

  // Commitment: the cluster nearest the previous tour's first (within half a cluster's extent)
  // stays first, so that the camera finishes a region before the tour's order flips to another
  // (a cluster's id changes whenever its cells do, hence by place, not by id).
  std::optional<std::size_t> committed;
  if (options_.commit_first_cluster && first_centroid_W_) {
    double best_d = 0.5 * options_.cluster_max_extent_m;
    for (std::size_t i = 0; i < in_tour.size(); ++i) {
      const double d = (clusters[in_tour[i]].centroid_W - *first_centroid_W_).norm();
      if (d < best_d) {
        best_d = d;
        committed = i + 1;
      }
    }
  }

  // 4. The previous tour refined.
  std::unordered_map<std::uint64_t, std::uint32_t> node_of_id;
  for (std::size_t i = 0; i < in_tour.size(); ++i) node_of_id[clusters[in_tour[i]].id] = i + 1;
  std::vector<std::uint32_t> previous;
  for (std::uint64_t id : tour_ids_)
    if (const auto it = node_of_id.find(id); it != node_of_id.end()) previous.push_back(it->second);
  std::vector<std::uint32_t> order;
  // Local first (after TARE's local horizon): the clusters whose viewpoints lie within
  // local_radius_m along the grid are all visited before any other, so that no frontier near the
  // robot is left behind; the tour still orders them and picks the exit toward the rest.
  std::vector<bool> local(n, false);
  bool any_local = false, any_remote = false;
  for (std::size_t i = 0; i < in_tour.size(); ++i) {
    local[i + 1] =
        options_.local_radius_m > 0.0 && start_length[in_tour[i]] <= options_.local_radius_m;
    (local[i + 1] ? any_local : any_remote) = true;
  }
  if (committed || (any_local && any_remote)) {
    TourCosts planning = costs;  // a forbidden leg costs more than every allowed tour
    constexpr double kForbidden = 1e6;
    for (std::size_t j = 1; j < n; ++j) {
      if (committed ? j != *committed : !local[j]) planning.cost[j] += kForbidden;
      if (committed) continue;
      for (std::size_t i = 1; i < n; ++i)
        if (i != j && !local[i] && local[j]) planning.cost[i * n + j] += kForbidden;
    }
    order = plan_tour(planning, previous);
  } else {
    order = plan_tour(costs, previous);
  }
  stats_.tour_cost_me = tour_cost(costs, order);
  tour_ids_.clear();
  tour_viewpoints_.clear();
  first_centroid_W_.reset();
  if (!order.empty()) first_centroid_W_ = clusters[in_tour[order.front() - 1]].centroid_W;
  std::vector<std::size_t> rank(K, in_tour.size());  // unreachable clusters last
  for (std::size_t r = 0; r < order.size(); ++r) {
    const std::uint32_t k = in_tour[order[r] - 1];
    // Nearest first within the local horizon: its clusters share the first tier.
    rank[k] = options_.local_nearest_first && local[order[r]] ? 0 : r;
    tour_ids_.push_back(clusters[k].id);
    tour_viewpoints_.push_back(input.candidates[*viewpoint[k]].T_W_C);
  }

  // 5. Values: by tour position, then by view distance (eq. 1 with the roll left free: one dot
  // product per candidate instead of a rotation's angle, over every candidate of the update).
  const double tiers = static_cast<double>(in_tour.size() + 1);
  for (std::uint32_t t = 0; t < input.targets.size(); ++t) {
    double best = kInf;
    for (std::uint32_t c = input.candidate_begin[t]; c < input.candidate_begin[t + 1]; ++c) {
      best = std::min(best, view_distance_me(input.T_W_C_start, input.candidates[c].T_W_C, w));
    }
    const double within = std::isfinite(best) ? std::exp(-best) : 0.0;
    const double r = static_cast<double>(rank[cluster_of[t]]);
    values[t] = (tiers - 1.0 - r + within) / tiers;
  }
  count_evaluation(input.candidates.size(), scored);
}

}  // namespace vantage::view_selection
