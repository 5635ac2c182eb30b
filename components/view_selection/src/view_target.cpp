#include "vantage/view_selection/view_target.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace vantage::view_selection {

namespace {

FrontierTriangle frontier_triangle(const mapping::TriangleInfo& info, std::uint32_t slot) {
  return {info.centroid_m.cast<double>(), info.normal.cast<double>(), info.area_m2, slot};
}

// The target of one spacing cell from its triangles (reordered in place): the member closest to
// the area-weighted centroid, with the cell's area and mean normal. Sums and ties go by position,
// so the result does not depend on the order of the members. Empty below min_area_m2.
std::optional<ViewTarget> cell_target(std::span<FrontierTriangle> members, double min_area_m2) {
  std::sort(members.begin(), members.end(),
            [](const FrontierTriangle& a, const FrontierTriangle& b) {
              return std::tie(a.centroid_W.x(), a.centroid_W.y(), a.centroid_W.z(), a.area_m2,
                              a.normal_W.x(), a.normal_W.y(), a.normal_W.z()) <
                     std::tie(b.centroid_W.x(), b.centroid_W.y(), b.centroid_W.z(), b.area_m2,
                              b.normal_W.x(), b.normal_W.y(), b.normal_W.z());
            });
  Vec3 weighted_centroid = Vec3::Zero();
  Vec3 weighted_normal = Vec3::Zero();
  double area = 0.0, weight_sum = 0.0;
  for (const FrontierTriangle& t : members) {
    // A tiny epsilon keeps degenerate (zero-area) triangles counted.
    const double w = t.area_m2 + 1e-12;
    weighted_centroid += w * t.centroid_W;
    weighted_normal += w * t.normal_W;
    area += t.area_m2;
    weight_sum += w;
  }
  if (members.empty() || area < min_area_m2) return std::nullopt;
  const Vec3 mean = weighted_centroid / weight_sum;
  // The member closest to the mean (ties broken by position: the first in the sorted order).
  const FrontierTriangle* best = nullptr;
  double best_d = 0.0;
  for (const FrontierTriangle& t : members) {
    const double d = (t.centroid_W - mean).squaredNorm();
    if (best == nullptr || d < best_d) {
      best = &t;
      best_d = d;
    }
  }
  Vec3 normal = weighted_normal;
  if (normal.norm() < 1e-9) normal = best->normal_W;  // opposing normals cancel: keep one
  ViewTarget target;
  target.position_W = best->centroid_W;
  target.normal_W = normal.normalized();
  target.frontier_area_m2 = area;
  target.triangle = best->triangle;
  return target;
}

}  // namespace

TargetCell TargetCell::of(const Vec3& p_W, double inv_spacing) {
  const auto q = [&](double x) { return static_cast<std::int64_t>(std::floor(x * inv_spacing)); };
  return {q(p_W.x()), q(p_W.y()), q(p_W.z())};
}

std::size_t TargetCellHash::operator()(const TargetCell& c) const {
  std::uint64_t h = static_cast<std::uint64_t>(c.x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(c.y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(c.z) * 0x165667B19E3779F9ull;
  return static_cast<std::size_t>(h ^ (h >> 29));
}

std::size_t extract_frontier_triangles(const mapping::LabeledMesh& mesh,
                                       std::vector<FrontierTriangle>& out) {
  out.clear();
  std::size_t frontier_labels = 0;
  for (std::size_t t = 0; t < mesh.info.size(); ++t) {
    const mapping::TriangleInfo& info = mesh.info[t];
    if (info.label != mapping::TriangleLabel::kFrontier) continue;
    ++frontier_labels;
    if (info.normal.isZero()) continue;  // degenerate: no direction to view it from
    out.push_back(frontier_triangle(info, static_cast<std::uint32_t>(t)));
  }
  return frontier_labels;
}

std::vector<ViewTarget> extract_view_targets(std::span<const FrontierTriangle> triangles,
                                             double min_spacing_m, double min_area_m2) {
  std::unordered_map<TargetCell, std::vector<FrontierTriangle>, TargetCellHash> cells;
  const double inv = 1.0 / min_spacing_m;
  for (const FrontierTriangle& t : triangles) cells[TargetCell::of(t.centroid_W, inv)].push_back(t);
  std::vector<std::pair<TargetCell, std::vector<FrontierTriangle>*>> sorted;
  sorted.reserve(cells.size());
  for (auto& [cell, members] : cells) sorted.emplace_back(cell, &members);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<ViewTarget> out;
  out.reserve(sorted.size());
  for (const auto& [cell, members] : sorted) {
    if (auto target = cell_target(*members, min_area_m2)) {
      target->id = static_cast<std::uint32_t>(out.size());
      out.push_back(*target);
    }
  }
  return out;
}

ViewTargetIndex::ViewTargetIndex(double min_spacing_m, double min_area_m2)
    : inv_spacing_(1.0 / min_spacing_m), min_area_m2_(min_area_m2) {
  if (!(min_spacing_m > 0.0) || !(min_area_m2 >= 0.0)) {
    throw std::invalid_argument(
        "view target index: expected a spacing > 0 m and a minimum area >= 0 m^2");
  }
}

void ViewTargetIndex::mark_dirty(std::uint32_t id) {
  if (!cells_[id].dirty) {
    cells_[id].dirty = true;
    dirty_.push_back(id);
  }
}

void ViewTargetIndex::remove_slot(std::uint32_t slot) {
  frontier_labels_ -= slot_frontier_[slot];
  slot_frontier_[slot] = 0;
  const std::uint32_t id = slot_cell_[slot];
  if (id == kNone) return;
  std::vector<std::uint32_t>& members = cells_[id].members;
  const std::uint32_t pos = slot_pos_[slot];
  members[pos] = members.back();
  slot_pos_[members[pos]] = pos;
  members.pop_back();
  slot_cell_[slot] = kNone;
  --frontier_triangles_;
  mark_dirty(id);
}

void ViewTargetIndex::add_slot(const mapping::LabeledMesh& mesh, std::uint32_t slot) {
  const mapping::TriangleInfo& info = mesh.info[slot];
  if (info.label != mapping::TriangleLabel::kFrontier) return;
  slot_frontier_[slot] = 1;
  ++frontier_labels_;
  if (info.normal.isZero()) return;  // degenerate: no direction to view it from
  const TargetCell cell = TargetCell::of(info.centroid_m.cast<double>(), inv_spacing_);
  auto [it, inserted] = cell_ids_.try_emplace(cell, kNone);
  if (inserted) {
    if (free_ids_.empty()) {
      it->second = static_cast<std::uint32_t>(cells_.size());
      cells_.emplace_back();
    } else {
      it->second = free_ids_.back();
      free_ids_.pop_back();
    }
    cells_[it->second].cell = cell;
  }
  const std::uint32_t id = it->second;
  slot_cell_[slot] = id;
  slot_pos_[slot] = static_cast<std::uint32_t>(cells_[id].members.size());
  cells_[id].members.push_back(slot);
  ++frontier_triangles_;
  mark_dirty(id);
}

void ViewTargetIndex::recompute_dirty(const mapping::LabeledMesh& mesh) {
  cells_recomputed_ = dirty_.size();
  for (const std::uint32_t id : dirty_) {
    CellState& c = cells_[id];
    c.dirty = false;
    if (c.members.empty()) {
      cell_ids_.erase(c.cell);
      c.has_target = false;
      free_ids_.push_back(id);
      continue;
    }
    scratch_.clear();
    for (const std::uint32_t slot : c.members)
      scratch_.push_back(frontier_triangle(mesh.info[slot], slot));
    const std::optional<ViewTarget> target = cell_target(scratch_, min_area_m2_);
    c.has_target = target.has_value();
    if (target) c.target = *target;
  }
  if (dirty_.empty()) return;  // targets_ holds them (rebuild() cleared it first)
  dirty_.clear();
  // In cell order, as extract_view_targets.
  std::vector<std::pair<TargetCell, std::uint32_t>> order;
  order.reserve(cell_ids_.size());
  for (const auto& [cell, id] : cell_ids_)
    if (cells_[id].has_target) order.emplace_back(cell, id);
  std::sort(order.begin(), order.end());
  targets_.clear();
  for (const auto& [cell, id] : order) {
    targets_.push_back(cells_[id].target);
    targets_.back().id = static_cast<std::uint32_t>(targets_.size() - 1);
  }
}

void ViewTargetIndex::rebuild(const mapping::LabeledMesh& mesh) {
  slot_cell_.assign(mesh.size(), kNone);
  slot_pos_.assign(mesh.size(), 0);
  slot_frontier_.assign(mesh.size(), 0);
  cells_.clear();
  free_ids_.clear();
  cell_ids_.clear();
  dirty_.clear();
  targets_.clear();
  frontier_labels_ = frontier_triangles_ = 0;
  for (std::uint32_t s = 0; s < mesh.size(); ++s) add_slot(mesh, s);
  recompute_dirty(mesh);
}

void ViewTargetIndex::update(const mapping::LabeledMesh& mesh, const mapping::MeshChange& change) {
  if (change.everything || change.previous_size != slot_cell_.size()) {
    rebuild(mesh);
    return;
  }
  const std::size_t size = mesh.size();
  for (std::size_t s = size; s < change.previous_size; ++s)
    remove_slot(static_cast<std::uint32_t>(s));
  for (const std::uint32_t s : change.written)
    if (s < change.previous_size) remove_slot(s);
  slot_cell_.resize(size, kNone);
  slot_pos_.resize(size, 0);
  slot_frontier_.resize(size, 0);
  for (const std::uint32_t s : change.written) add_slot(mesh, s);
  recompute_dirty(mesh);
}

}  // namespace vantage::view_selection
