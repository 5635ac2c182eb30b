// Ground truth for a scene: the observable surface (for surface coverage) and the true free
// space (for free-space completeness), both evaluated against predicates supplied by the
// mapping side, so the map plugs in without changes here.
//
// Surface samples: every triangle of every object (room included) gets about
// samples_per_m2 points, placed by a 2-D low-discrepancy sequence (R2) folded into the triangle;
// fractional counts carry over between the triangles of an object, so small triangles are
// sampled too. Deterministic: same scene and params give the same samples.
//
// Observability: a sample is observable when at least one candidate camera position c sees it:
//   - candidates lie along directions within max_incidence_rad of the sample's normal (the
//     normal itself, then rings of directions) at distances candidate_distances_m within the
//     sensor range [min_range_m, max_range_m] (the camera looks straight at the sample, so its
//     z-depth is the distance);
//   - c is inside the bounds shrunk by the robot radius, and the robot sphere of
//     robot_radius_m around c touches no scene triangle (Embree point query);
//   - the segment from the sample (lifted 0.1 mm off the surface) to c hits nothing (one Embree
//     ray per direction; candidates at or beyond its first hit are blocked). Scene solids are
//     closed, so a candidate inside an object is blocked;
//   - the sample is not on a face in contact with another solid (an object's bottom on a table,
//     the floor under a cabinet): a point 0.1 mm off it lies inside that solid.
//   Cost: SIMENV1 (~2.7e5 samples) about 0.2 s on two cores; free space at 2 cm another 0.1-0.2 s.
//   Candidates are not checked for connectivity to the start pose (the room's free space is one
//   piece for a 0.1 m sphere in SIMENV0/1/2).
//
// Free space: centres of the voxel grid of edge voxel_size_m that tiles the bounds from
// bounds.min (centre i: min + (i + 0.5) * voxel_size_m, for i < floor(extent / voxel)), inside
// the room (when the scene has one), not inside any object (SceneObject::contains: analytic for
// primitives, ray parity for meshes) and farther than free_clearance_voxels * voxel_size_m from
// every surface (room walls included).
//
// Thread safety: immutable after construction; const methods may run concurrently (the
// predicates are called from the calling thread only, in sample order).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <array>

#include "vantage/common/camera.hpp"
#include "vantage/common/geometry.hpp"
#include "vantage/common/ray_caster.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::sim {

struct GroundTruthParams {
  double samples_per_m2 = 1.0e4;  // about one per cm^2
  double voxel_size_m = 0.05;     // free-space grid
  double free_clearance_voxels = 0.5;
  double robot_radius_m = 0.1;  // candidate camera positions keep this clearance
  double min_range_m = 0.5;     // sensor range
  double max_range_m = 4.0;
  std::vector<double> candidate_distances_m = {1.0, 0.6, 1.6, 2.5};  // clipped to the range
  double max_incidence_rad = 1.3;  // ~75 deg between view ray and normal
  int incidence_rings = 3;         // rings of directions between the normal and the max angle
  int ring_directions = 12;        // directions on the outermost ring (fewer further in)
  bool compute_free_space = true;
  // Keep every sample for samples() (tests); otherwise only the observable ones are kept (the
  // others are half the memory of a large scene and nothing reads them).
  bool keep_all_samples = false;
};

struct SurfaceSample {
  Vec3 point_W;
  Vec3 normal_W;             // unit, outward (into the room for room parts)
  std::int32_t object = -1;  // index into Scene::objects
  bool observable = false;
};

class GroundTruth {
 public:
  // Samples, observability and free voxels; parallel with TBB. Throws std::invalid_argument
  // for non-positive densities or voxel sizes.
  GroundTruth(const Scene& scene, GroundTruthParams params = {});

  const GroundTruthParams& params() const { return params_; }
  // Every sample, observable or not; empty unless params().keep_all_samples.
  const std::vector<SurfaceSample>& samples() const { return samples_; }
  std::size_t observable_count() const { return observable_count_; }
  // Observable samples only (the coverage denominator), compacted.
  const std::vector<SurfaceSample>& observable_samples() const { return observable_; }
  // The true free voxels: cells of a grid of edge params().voxel_size_m from the scene's bounds'
  // minimum corner, one bit each (a 10 x 10 x 3 m space at 2 cm is 4.7 MB, where its centres
  // would take 900 MB).
  std::size_t free_voxel_count() const { return free_count_; }
  const std::array<int, 3>& free_grid_size() const { return free_n_; }
  const Vec3& free_grid_origin() const { return free_origin_; }
  // Whether cell (i, j, k) is free (false outside the grid).
  bool is_free_cell(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i >= free_n_[0] || j >= free_n_[1] || k >= free_n_[2])
      return false;
    const std::size_t b = cell_bit(i, j, k);
    return (free_bits_[b >> 6] >> (b & 63)) & 1u;
  }
  // Linear index of cell (i, j, k), x fastest (the bit of is_free_cell).
  std::size_t free_cell_index(int i, int j, int k) const { return cell_bit(i, j, k); }
  Vec3 free_cell_center(int i, int j, int k) const {
    return free_origin_ + params_.voxel_size_m * Vec3(i + 0.5, j + 0.5, k + 0.5);
  }
  // Calls f(centre_W) for every free cell, in grid order (x fastest).
  template <class F>
  void for_each_free_voxel(F&& f) const {
    for (int k = 0; k < free_n_[2]; ++k)
      for (int j = 0; j < free_n_[1]; ++j)
        for (int i = 0; i < free_n_[0]; ++i)
          if (is_free_cell(i, j, k)) f(free_cell_center(i, j, k));
  }
  // Total observable surface area estimate, m^2 (observable samples / density).
  double observable_area_m2() const { return observable_count_ / params_.samples_per_m2; }

  // Keeps only the observable samples i with keep[i] (keep: one entry per observable sample):
  // what a robot that cannot reach every candidate view can observe (an arm, paper fig. 9).
  // Throws std::invalid_argument on a size mismatch.
  void restrict_observable(const std::vector<char>& keep);

  // Fraction of observable samples for which observed(point_W, normal_W) is true; O(samples)
  // predicate calls. 1.0 for a scene with no observable sample.
  double surface_coverage(
      const std::function<bool(const Vec3& point_W, const Vec3& normal_W)>& observed) const;
  // Fraction of true free voxel centres for which known_free(centre_W) is true; 1.0 when there
  // are none.
  double free_space_completeness(const std::function<bool(const Vec3& centre_W)>& known_free) const;

 private:
  GroundTruthParams params_;
  std::vector<SurfaceSample> samples_;
  std::vector<SurfaceSample> observable_;
  std::size_t observable_count_ = 0;
  std::size_t cell_bit(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * free_n_[1] + j) * free_n_[0] + i;
  }
  std::vector<std::uint64_t> free_bits_;
  std::array<int, 3> free_n_{0, 0, 0};
  Vec3 free_origin_ = Vec3::Zero();
  std::size_t free_count_ = 0;
};

// Which observable samples a camera at any of the optical poses T_W_C sees: in the image, the
// z-depth inside [min_range_m, max_range_m], facing the camera within max_incidence_rad, and not
// hidden (the scene rendered from the pose at these intrinsics is no nearer than the sample, up
// to a tolerance of 1.5 pixel footprints at the sample's depth and slope, at least 5 mm).
// One Embree render per pose (TBB-parallel); samples already seen are not tested again.
// `seen` (one entry per observable sample) is updated in place; returns how many it newly marks.
std::size_t mark_samples_seen(const GroundTruth& truth, const RayCaster& scene,
                              std::span<const Isometry3> T_W_C, const CameraIntrinsics& intrinsics,
                              std::vector<char>& seen);

}  // namespace vantage::sim
