// Object segmentation (paper §3, §7.3): the likely-changed surface of the map becomes object
// hypotheses, each with its own model; the background surface seen to be gone becomes removed
// regions.
//
// - A surface triangle of the map mesh is likely changed when the change grid's p_added at its
//   centroid exceeds likely_changed_probability (paper: 0.6), and the background map saw free
//   space there, at least min_background_clearance_voxels in front of its own surface (the signed
//   distance at the centroid). Frontier triangles never are. Per-pixel evidence alone is fooled
//   at the background's silhouettes: a table's edge or a leg that the background map placed half
//   a voxel off reads as something new standing half a voxel in front of it.
// - Objects are the connected regions (triangles sharing a vertex) of likely-changed triangles
//   with at least min_object_area_m2 of surface; smaller ones are left as noise. Objects in
//   contact form one region (change detection alone cannot split them).
// - Ids are stable over updates: a region takes the id of the previous object whose voxels
//   (the grid voxels of its triangles' centroids) it overlaps most, greedily by overlap, each
//   previous id used once. When regions merge, the merged one keeps the id of the previous
//   object it overlaps most; when one splits, the part that overlaps it most keeps the id and
//   the others get new ones. New ids count up from 1 and are never reused.
// - Each object keeps its triangles of the map mesh as a mesh of their own (`map_mesh`); its
//   model (`mesh`, integrated from the pixels attributed to it) is ObjectModelMap's.
//   `frontier_triangles` counts the map's frontier triangles that share a vertex with it: an
//   object with none is complete (seen all around, as far as the map can tell).
// - Removed regions: connected regions of the background map's surface triangles whose p_removed
//   exceeds likely_changed_probability, that the background measured (a ray ended less than the
//   truncation behind the voxel at the centroid or a face neighbour: not the closed band under a
//   thin top that only rays from above made), and where the current map now holds known free
//   space (the signed distance at the centroid more than a voxel: rays crossed where the surface
//   was), with at least min_object_area_m2 and at least min_removed_width_voxels across (the
//   region's second principal width, region_width_m). Per-pixel evidence alone is fooled where
//   the background map placed a thin part a voxel off, or inferred a surface it never measured;
//   a strip narrower than two voxels along a table leg is the background's own error.
//
// Frames: world W, metres. Thread safety: an ObjectSegmenter is used by one thread at a time
// (it keeps the previous objects for the ids); results are plain values.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/object_modeling/change_grid.hpp"

namespace vantage::object_modeling {

struct SegmentationConfig {
  double likely_changed_probability = 0.6;
  double min_object_area_m2 = 0.002;  // 20 cm^2 of surface
  // How far in front of the background's surface (background voxels, by its signed distance) a
  // likely-changed triangle's centroid must lie.
  double min_background_clearance_voxels = 1.0;
  // Removed regions narrower than this (background voxels, region_width_m) are not removals.
  double min_removed_width_voxels = 2.0;
  // Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

// A connected region of a mesh: its triangles and what they span.
struct MeshRegion {
  std::vector<std::uint32_t> triangles;  // indices into the mesh it was found in
  Vec3 centroid_m = Vec3::Zero();        // area-weighted
  Aabb bounds_m{Vec3::Zero(), Vec3::Zero()};
  double area_m2 = 0.0;
};

struct ObjectModel {
  std::uint32_t id = 0;
  MeshRegion region;
  mapping::LabeledMesh map_mesh;       // the region's triangles of the map mesh
  mapping::LabeledMesh mesh;           // its model: its own surface (ObjectModelMap)
  std::size_t frontier_triangles = 0;  // map frontier triangles sharing a vertex with it
  bool complete() const { return frontier_triangles == 0; }
};

struct Segmentation {
  std::vector<std::uint8_t> likely_changed;   // per map mesh triangle: 1 likely changed
  std::vector<std::int32_t> triangle_object;  // per map mesh triangle: index into objects, -1
  std::vector<ObjectModel> objects;           // by id
  std::size_t likely_changed_triangles = 0;
};

// The connected regions (triangles sharing a vertex) of the triangles with selected[t] != 0,
// each with at least min_area_m2, in the order of their smallest triangle index.
std::vector<MeshRegion> connected_regions(const mapping::LabeledMesh& mesh,
                                          const std::vector<std::uint8_t>& selected,
                                          double min_area_m2);

// How wide a region is across its length (m): sqrt(12 λ2), λ2 the second largest eigenvalue of
// the covariance of its surface (uniform density): a strip of width w gives w, a rectangle its
// smaller side.
double region_width_m(const mapping::LabeledMesh& mesh, const MeshRegion& region);

// The submesh of `triangles` (their vertices renumbered in order of first use).
mapping::LabeledMesh submesh(const mapping::LabeledMesh& mesh,
                             const std::vector<std::uint32_t>& triangles);

// Per triangle of `mesh`: 1 where it is a surface triangle whose channel probability at its
// centroid exceeds `probability` (added: p_added; else p_removed).
std::vector<std::uint8_t> likely_changed_triangles(const mapping::LabeledMesh& mesh,
                                                   const ChangeGridSnapshot& grid,
                                                   double probability, bool added = true);

class ObjectSegmenter {
 public:
  // Throws std::invalid_argument for a bad config.
  explicit ObjectSegmenter(SegmentationConfig config);

  // Segments the current map mesh with the current change grid against the background map (see
  // the file comment).
  Segmentation segment(const mapping::LabeledMesh& mesh, const ChangeGridSnapshot& grid,
                       const mapping::MapSnapshot& background_map);

  // The removed regions of the background mesh, given the current map.
  std::vector<MeshRegion> removed_regions(const BackgroundModel& background,
                                          const ChangeGridSnapshot& grid,
                                          const mapping::MapSnapshot& current_map) const;

  const SegmentationConfig& config() const { return config_; }

 private:
  SegmentationConfig config_;
  // The previous objects' voxels -> id, for stable ids.
  std::unordered_map<mapping::VoxelIndex, std::uint32_t, mapping::Index3Hash> previous_voxels_;
  std::uint32_t next_id_ = 1;
};

}  // namespace vantage::object_modeling
