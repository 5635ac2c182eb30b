// Frontier view targets (paper §6): the centroid and normal of frontier triangles, subsampled
// with a minimum spacing so that a room-sized map's 10^5..10^6 frontier triangles become a few
// thousand candidates. Thread safety: plain values and pure functions.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/mapping/mesh.hpp"

namespace vantage::view_selection {

// One frontier triangle as view selection sees it (extracted from the labeled mesh).
struct FrontierTriangle {
  Vec3 centroid_W = Vec3::Zero();
  Vec3 normal_W = Vec3::UnitZ();  // unit, pointing into known-free space
  double area_m2 = 0.0;
  std::uint32_t triangle = 0;  // its index in the labeled mesh it came from
};

// A candidate view target: a representative frontier triangle of a spacing cell.
struct ViewTarget {
  Vec3 position_W = Vec3::Zero();
  Vec3 normal_W = Vec3::UnitZ();  // unit, into free space
  double frontier_area_m2 = 0.0;  // total frontier area of the cell it represents
  std::uint32_t id = 0;           // index in the target list (stable for one update)
  std::uint32_t triangle = 0;     // the representative triangle's index in the labeled mesh
};

// The frontier triangles of a labeled mesh as view selection sees them (what the component
// extracts after each re-mesh): `out` is cleared and refilled with every frontier triangle that
// has a normal (degenerate ones give no direction to view from). Returns the number of
// frontier-labeled triangles, degenerate ones included.
std::size_t extract_frontier_triangles(const mapping::LabeledMesh& mesh,
                                       std::vector<FrontierTriangle>& out);

// Groups triangles into cubic cells of edge `min_spacing_m` and keeps, per cell, the triangle
// closest to the cell's area-weighted centroid, with the cell's summed area and mean normal
// direction. Deterministic: the output is sorted by cell index, independent of the order of
// `triangles`. Cells whose total area is below `min_area_m2` are dropped (mesh specks).
std::vector<ViewTarget> extract_view_targets(std::span<const FrontierTriangle> triangles,
                                             double min_spacing_m, double min_area_m2 = 0.0);

}  // namespace vantage::view_selection
