// Predicates that connect a map to the simulation's ground truth (sim's surface_coverage and
// free_space_completeness take predicates, so sim does not depend on mapping).
// The returned predicates hold the snapshot (shared blocks) and are safe to call from any number
// of threads at once.
#pragma once

#include <functional>

#include "vantage/common/geometry.hpp"
#include "vantage/mapping/map_snapshot.hpp"

namespace vantage::mapping {

// observed(p_W, n_W): the map has measured the surface point p (world, m) with outward unit
// normal n. Two conditions:
// - a zero crossing of the map lies within radius of p (the point on a grid edge between two
//   observed voxels of opposite signs where the interpolated signed distance is 0: a vertex of
//   the mesh), facing n (its positive end on n's side along that axis), and measured: its
//   positive voxel, or a face neighbour of it, was in front of a surface some ray hit
//   (kVoxelFrontBand; the mesher's rule for unmeasured surfaces). A crossing inferred from views
//   elsewhere (a thin top seen from above and carved below) does not count;
// - the voxel just in front of the surface (p + 1.5 voxels * n) is observed with positive signed
//   distance (so the back of a thin object seen only from the front does not count).
// The crossing, not a voxel's |sdf|, locates the surface: the voxels next to a surface seen
// obliquely, or crossed by many rays that end beyond it, keep distances near the truncation
// while the crossing stays in place. radius_m <= 0 selects 1.5 voxels.
std::function<bool(const Vec3&, const Vec3&)> make_observed_predicate(MapSnapshot snapshot,
                                                                      double radius_m = 0.0);

// known_free(p_W): the voxel at p is observed with positive signed distance (free, or near a
// surface on its free side).
std::function<bool(const Vec3&)> make_known_free_predicate(MapSnapshot snapshot);
// The same rule for one voxel (null: not allocated), for callers that walk a block's voxels.
inline bool known_free(const TsdfVoxel* v) {
  return v && v->weight > 0.0f && v->sdf_m > 0.0f;
}

}  // namespace vantage::mapping
