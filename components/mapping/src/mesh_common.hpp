// Shared by the fast (per-block) mesher and the reference (whole-map) mesher, so both compute
// bit-identical vertices and labels. Private to the mapping library.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "vantage/common/file_io.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/mapping/voxel.hpp"

namespace vantage::mapping::detail {

inline constexpr Rgb8 kFrontierGreen = {0, 255, 0};
inline constexpr Rgb8 kUncoloredGray = {170, 170, 170};

// Field value meshed: sdf for observed voxels, -truncation for unseen (or missing) ones.
inline float field_value(const TsdfVoxel* v, float trunc) {
  return (v && v->weight > 0.0f) ? v->sdf_m : -trunc;
}
inline bool observed(const TsdfVoxel* v) {
  return v && v->weight > 0.0f;
}
// Whether one of the 6 face neighbours of voxel v is kVoxelFrontBand; voxel_at(VoxelIndex)
// returns a voxel or null.
template <class VoxelAt>
bool face_neighbour_has_front_band(const VoxelIndex& v, VoxelAt&& voxel_at) {
  static constexpr int kFaces[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                       {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (const auto& d : kFaces) {
    const TsdfVoxel* n = voxel_at(VoxelIndex{v.x + d[0], v.y + d[1], v.z + d[2]});
    if (n && (n->flags & kVoxelFrontBand)) return true;
  }
  return false;
}
// Whether the crossing on the grid edge between voxels a and b (field values va, vb of opposite
// signs) is frontier: an unseen end, or (when `unmeasured_is_frontier`) a positive end that no
// ray saw in front of a measured surface, neither itself nor any of its 6 face neighbours
// (kVoxelFrontBand): a crossing inferred from views elsewhere
// (MapConfig::unmeasured_surfaces_are_frontier). The neighbours count because at an edge or a
// corner of a thin object the voxel in front of the crossing lies diagonally off every face that
// rays measured; `neighbour_flagged()` answers for them and is called only when needed.
template <class NeighbourFlagged>
inline bool frontier_edge(const TsdfVoxel* a, const TsdfVoxel* b, float va,
                          bool unmeasured_is_frontier, NeighbourFlagged&& neighbour_flagged) {
  if (!observed(a) || !observed(b)) return true;
  if (!unmeasured_is_frontier) return false;
  const TsdfVoxel* positive = va >= 0.0f ? a : b;
  if (positive->flags & kVoxelFrontBand) return false;
  return !neighbour_flagged(positive == a);
}

// The vertex on the grid edge from voxel a (global index) along `axis`, where the field goes from
// va to vb (opposite signs).
inline Eigen::Vector3f edge_vertex(const VoxelIndex& a, int axis, float va, float vb, float vs) {
  const float t = va / (va - vb);
  Eigen::Vector3f p((static_cast<float>(a.x) + 0.5f) * vs, (static_cast<float>(a.y) + 0.5f) * vs,
                    (static_cast<float>(a.z) + 0.5f) * vs);
  p[axis] += t * vs;
  return p;
}

inline Rgb8 edge_color(const TsdfVoxel* a, const TsdfVoxel* b, float va, float vb) {
  if (!observed(a) || !observed(b)) return kFrontierGreen;
  const bool ca = a->flags & kVoxelHasColor, cb = b->flags & kVoxelHasColor;
  if (!ca && !cb) return kUncoloredGray;
  if (!ca) return b->color;
  if (!cb) return a->color;
  const float t = va / (va - vb);
  Rgb8 c;
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(a->color[k] + t * (b->color[k] - a->color[k]) + 0.5f);
  return c;
}

inline TriangleInfo triangle_info(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
                                  const Eigen::Vector3f& p2, TriangleLabel label) {
  TriangleInfo info;
  info.centroid_m = (p0 + p1 + p2) / 3.0f;
  const Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
  const float len = n.norm();
  info.area_m2 = 0.5f * len;
  if (len > 1e-12f) info.normal = n / len;
  info.label = label;
  return info;
}

// Key of a grid edge in global voxel coordinates (minimum voxel, axis).
inline std::uint64_t edge_key(const VoxelIndex& a, int axis) {
  // 20 bits per coordinate: voxel indices within +-2^19 (about 10 km at 2 cm).
  auto u = [](std::int32_t x) { return static_cast<std::uint64_t>(x + (1 << 19)) & 0xFFFFF; };
  return (u(a.x) << 42) | (u(a.y) << 22) | (u(a.z) << 2) | static_cast<std::uint64_t>(axis);
}

}  // namespace vantage::mapping::detail
