#include "vantage/view_selection/frontier_clusters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

namespace vantage::view_selection {

FrontierClusters::FrontierClusters(FrontierClustersConfig config) : config_(config) {
  if (!(std::isfinite(config_.cell_m) && config_.cell_m > 0.0)) {
    throw std::invalid_argument("frontier clusters: cell_m must be a positive length in m");
  }
  if (!(std::isfinite(config_.max_extent_m) && config_.max_extent_m > 0.0)) {
    throw std::invalid_argument("frontier clusters: max_extent_m must be a positive length in m");
  }
}

std::size_t FrontierClusters::CellHash::operator()(const ClusterCell& c) const {
  std::uint64_t h = static_cast<std::uint32_t>(c.x);
  h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(c.y);
  h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(c.z);
  return static_cast<std::size_t>(h ^ (h >> 29));
}

ClusterCell FrontierClusters::cell_of(const Vec3& p_W) const {
  const auto f = [&](double v) {
    return static_cast<std::int32_t>(std::floor(v / config_.cell_m));
  };
  return {f(p_W.x()), f(p_W.y()), f(p_W.z())};
}

void FrontierClusters::collect_cells(std::span<const ViewTarget> targets,
                                     std::vector<ClusterCell>& cells,
                                     std::vector<ClusterCell>& target_cells) const {
  target_cells.clear();
  for (const ViewTarget& t : targets) target_cells.push_back(cell_of(t.position_W));
  cells = target_cells;
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
}

void FrontierClusters::update(std::span<const ViewTarget> targets) {
  std::vector<ClusterCell> now, target_cells;
  collect_cells(targets, now, target_cells);
  const std::unordered_set<ClusterCell, CellHash> now_set(now.begin(), now.end());
  stats_ = {};
  // Components that lose a cell (they may split) or touch a new one (they may merge).
  std::unordered_set<std::uint64_t> affected;
  std::vector<ClusterCell> removed;
  for (const auto& [cell, id] : cluster_of_cell_) {
    if (!now_set.contains(cell)) removed.push_back(cell);
  }
  for (const ClusterCell& c : removed) {
    affected.insert(component_of_cluster_.at(cluster_of_cell_.at(c)));
    cluster_of_cell_.erase(c);
  }
  std::vector<ClusterCell> seeds;
  for (const ClusterCell& c : now) {
    if (cluster_of_cell_.contains(c)) continue;
    seeds.push_back(c);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cluster_of_cell_.find({c.x + dx, c.y + dy, c.z + dz});
          if (it != cluster_of_cell_.end() && it->second != 0)
            affected.insert(component_of_cluster_.at(it->second));
        }
  }
  stats_.cells_added = seeds.size();
  stats_.cells_removed = removed.size();
  for (const ClusterCell& c : seeds) cluster_of_cell_.emplace(c, 0);
  for (std::uint64_t component : affected) {
    for (std::uint64_t id : clusters_of_component_.at(component)) {
      for (const ClusterCell& c : cells_of_cluster_.at(id)) {
        if (now_set.contains(c)) seeds.push_back(c);
      }
    }
    clusters_of_component_.erase(component);
  }
  derive(std::move(seeds));
  finish(targets, target_cells);
}

void FrontierClusters::rebuild(std::span<const ViewTarget> targets) {
  std::vector<ClusterCell> now, target_cells;
  collect_cells(targets, now, target_cells);
  stats_ = {};
  cluster_of_cell_.clear();
  cells_of_cluster_.clear();
  component_of_cluster_.clear();
  clusters_of_component_.clear();
  for (const ClusterCell& c : now) cluster_of_cell_.emplace(c, 0);
  stats_.cells_added = now.size();
  derive(std::move(now));
  finish(targets, target_cells);
}

void FrontierClusters::derive(std::vector<ClusterCell> seeds) {
  std::sort(seeds.begin(), seeds.end());
  std::unordered_set<ClusterCell, CellHash> visited;
  std::vector<ClusterCell> component, stack;
  for (const ClusterCell& seed : seeds) {
    if (visited.contains(seed)) continue;
    component.clear();
    stack.assign(1, seed);
    visited.insert(seed);
    while (!stack.empty()) {
      const ClusterCell c = stack.back();
      stack.pop_back();
      component.push_back(c);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const ClusterCell n{c.x + dx, c.y + dy, c.z + dz};
            if ((dx | dy | dz) == 0 || !cluster_of_cell_.contains(n) || visited.contains(n))
              continue;
            visited.insert(n);
            stack.push_back(n);
          }
    }
    stats_.cells_relabeled += component.size();
    std::sort(component.begin(), component.end());
    cut(component, next_component_++);
  }
}

void FrontierClusters::forget_cluster(std::uint64_t id) {
  cells_of_cluster_.erase(id);
  component_of_cluster_.erase(id);
}

void FrontierClusters::cut(std::vector<ClusterCell> cells, std::uint64_t component) {
  ClusterCell lo = cells.front(), hi = cells.front();
  for (const ClusterCell& c : cells) {
    lo = {std::min(lo.x, c.x), std::min(lo.y, c.y), std::min(lo.z, c.z)};
    hi = {std::max(hi.x, c.x), std::max(hi.y, c.y), std::max(hi.z, c.z)};
  }
  const std::int32_t span[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (span[a] > span[axis]) axis = a;
  const auto coord = [axis](const ClusterCell& c) {
    return axis == 0 ? c.x : axis == 1 ? c.y : c.z;
  };
  if (span[axis] > 0 && (span[axis] + 1) * config_.cell_m > config_.max_extent_m) {
    // Median cell along the axis (cells are sorted, so the choice depends on the set alone).
    std::vector<std::int32_t> values;
    for (const ClusterCell& c : cells) values.push_back(coord(c));
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    std::int32_t split = values[values.size() / 2];
    if (split == (axis == 0 ? lo.x : axis == 1 ? lo.y : lo.z)) ++split;  // both halves non-empty
    std::vector<ClusterCell> below, above;
    for (const ClusterCell& c : cells) (coord(c) < split ? below : above).push_back(c);
    cut(std::move(below), component);
    cut(std::move(above), component);
    return;
  }
  // Keep the id of a cluster whose cells did not change (cells are sorted on both sides).
  std::uint64_t id = 0;
  if (const auto it = cluster_of_cell_.find(cells.front()); it != cluster_of_cell_.end()) {
    const auto old = cells_of_cluster_.find(it->second);
    if (old != cells_of_cluster_.end() && old->second == cells) id = it->second;
  }
  if (id == 0) {
    // The old clusters these cells belonged to are gone.
    for (const ClusterCell& c : cells) {
      const std::uint64_t old_id = cluster_of_cell_.at(c);
      if (old_id != 0) forget_cluster(old_id);
    }
    id = next_id_++;
    ++stats_.clusters_changed;
    for (const ClusterCell& c : cells) cluster_of_cell_[c] = id;
    cells_of_cluster_[id] = std::move(cells);
  }
  component_of_cluster_[id] = component;
  clusters_of_component_[component].push_back(id);
}

void FrontierClusters::finish(std::span<const ViewTarget> targets,
                              const std::vector<ClusterCell>& target_cells) {
  // Clusters whose cells all went away.
  for (auto it = cells_of_cluster_.begin(); it != cells_of_cluster_.end();) {
    const auto owner = cluster_of_cell_.find(it->second.front());
    if (owner == cluster_of_cell_.end() || owner->second != it->first) {
      component_of_cluster_.erase(it->first);
      it = cells_of_cluster_.erase(it);
    } else {
      ++it;
    }
  }
  clusters_.clear();
  for (const auto& [id, cells] : cells_of_cluster_) clusters_.push_back({id, cells, {}, 0});
  std::sort(clusters_.begin(), clusters_.end(),
            [](const FrontierCluster& a, const FrontierCluster& b) { return a.id < b.id; });
  std::unordered_map<std::uint64_t, std::uint32_t> index;
  for (std::uint32_t i = 0; i < clusters_.size(); ++i) index.emplace(clusters_[i].id, i);
  target_cluster_.resize(targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const std::uint32_t k = index.at(cluster_of_cell_.at(target_cells[t]));
    target_cluster_[t] = k;
    clusters_[k].centroid_W += targets[t].position_W;
    ++clusters_[k].target_count;
  }
  for (FrontierCluster& c : clusters_) {
    if (c.target_count > 0) c.centroid_W /= c.target_count;
  }
  stats_.cells = cluster_of_cell_.size();
  stats_.clusters = clusters_.size();
}

}  // namespace vantage::view_selection
