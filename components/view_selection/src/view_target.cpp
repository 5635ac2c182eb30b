#include "vantage/view_selection/view_target.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_map>

namespace vantage::view_selection {

namespace {

struct Cell {
  std::int64_t x, y, z;
  friend bool operator==(const Cell&, const Cell&) = default;
  friend bool operator<(const Cell& a, const Cell& b) {
    return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
  }
};
struct CellHash {
  std::size_t operator()(const Cell& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.x) * 0x9E3779B97F4A7C15ull ^
                      static_cast<std::uint64_t>(c.y) * 0xC2B2AE3D27D4EB4Full ^
                      static_cast<std::uint64_t>(c.z) * 0x165667B19E3779F9ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

struct Accumulator {
  Vec3 weighted_centroid = Vec3::Zero();
  Vec3 weighted_normal = Vec3::Zero();
  double area = 0.0;
  std::vector<std::size_t> members;
};

}  // namespace

std::size_t extract_frontier_triangles(const mapping::LabeledMesh& mesh,
                                       std::vector<FrontierTriangle>& out) {
  out.clear();
  std::size_t frontier_labels = 0;
  for (std::size_t t = 0; t < mesh.info.size(); ++t) {
    const mapping::TriangleInfo& info = mesh.info[t];
    if (info.label != mapping::TriangleLabel::kFrontier) continue;
    ++frontier_labels;
    if (info.normal.isZero()) continue;  // degenerate: no direction to view it from
    out.push_back({info.centroid_m.cast<double>(), info.normal.cast<double>(), info.area_m2,
                   static_cast<std::uint32_t>(t)});
  }
  return frontier_labels;
}

std::vector<ViewTarget> extract_view_targets(std::span<const FrontierTriangle> triangles,
                                             double min_spacing_m, double min_area_m2) {
  std::unordered_map<Cell, Accumulator, CellHash> cells;
  const double inv = 1.0 / min_spacing_m;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const FrontierTriangle& t = triangles[i];
    const Cell c{static_cast<std::int64_t>(std::floor(t.centroid_W.x() * inv)),
                 static_cast<std::int64_t>(std::floor(t.centroid_W.y() * inv)),
                 static_cast<std::int64_t>(std::floor(t.centroid_W.z() * inv))};
    cells[c].members.push_back(i);
  }
  std::vector<std::pair<Cell, const Accumulator*>> sorted;
  sorted.reserve(cells.size());
  for (const auto& [cell, acc] : cells) sorted.emplace_back(cell, &acc);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });

  std::vector<ViewTarget> out;
  out.reserve(sorted.size());
  auto position_less = [&](std::size_t a, std::size_t b) {
    const Vec3& pa = triangles[a].centroid_W;
    const Vec3& pb = triangles[b].centroid_W;
    return std::tie(pa.x(), pa.y(), pa.z(), triangles[a].area_m2) <
           std::tie(pb.x(), pb.y(), pb.z(), triangles[b].area_m2);
  };
  for (auto& [cell, acc] : cells) {
    // Sums in a fixed order, so the result does not depend on the order of the input.
    std::sort(acc.members.begin(), acc.members.end(), position_less);
    acc.weighted_centroid.setZero();
    acc.weighted_normal.setZero();
    acc.area = 0.0;
    for (std::size_t m : acc.members) {
      const FrontierTriangle& t = triangles[m];
      const double w = t.area_m2 + 1e-12;
      acc.weighted_centroid += w * t.centroid_W;
      acc.weighted_normal += w * t.normal_W;
      acc.area += t.area_m2;
    }
  }
  for (const auto& [cell, acc] : sorted) {
    if (acc->area < min_area_m2) continue;
    // A tiny epsilon keeps degenerate (zero-area) triangles counted.
    double weight_sum = 0.0;
    for (std::size_t m : acc->members) weight_sum += triangles[m].area_m2 + 1e-12;
    const Vec3 mean = acc->weighted_centroid / weight_sum;
    // The member closest to the mean (ties broken by position, not by input order).
    const FrontierTriangle* best = nullptr;
    double best_d = 0.0;
    for (std::size_t m : acc->members) {
      const FrontierTriangle& t = triangles[m];
      const double d = (t.centroid_W - mean).squaredNorm();
      if (best == nullptr || d < best_d ||
          (d == best_d &&
           std::lexicographical_compare(t.centroid_W.data(), t.centroid_W.data() + 3,
                                        best->centroid_W.data(), best->centroid_W.data() + 3))) {
        best = &t;
        best_d = d;
      }
    }
    Vec3 normal = acc->weighted_normal;
    if (normal.norm() < 1e-9) normal = best->normal_W;  // opposing normals cancel: keep one
    ViewTarget target;
    target.position_W = best->centroid_W;
    target.normal_W = normal.normalized();
    target.frontier_area_m2 = acc->area;
    target.id = static_cast<std::uint32_t>(out.size());
    target.triangle = best->triangle;
    out.push_back(target);
  }
  return out;
}

}  // namespace vantage::view_selection
