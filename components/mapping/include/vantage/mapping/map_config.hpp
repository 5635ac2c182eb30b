// Configuration of the sparse TSDF map. Plain struct with in-class defaults; units in names.
// Thread safety: plain values.
#pragma once

#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/common/yaml_reader.hpp"

namespace vantage::mapping {

struct MapConfig {
  double voxel_size_m = 0.02;    // edge of a voxel
  double truncation_voxels = 4;  // truncation distance of the signed distance, in voxels
  double max_weight = 100.0;     // cap of the accumulated weight (>= 1)
  // The scene bounds, world frame. Blocks exist within these bounds padded by one block, so that
  // surfaces on the bounds are represented; nothing outside is ever mapped, and frontier
  // triangles that touch a voxel outside the bounds are not emitted (the bounds' faces are not
  // frontier; see MeshOptions::frontier_on_bounds).
  Aabb bounds_m{Vec3(-2.0, -2.0, -0.5), Vec3(2.0, 2.0, 2.5)};
  // Depth readings farther than this are ignored even when the camera reports them (metres);
  // the camera's own [min_range_m, max_range_m] always applies.
  double max_integration_range_m = 4.0;
  // Threads for integration and meshing; 0 = all the machine has (TBB's default).
  int threads = 0;
  // Whether voxel colors are integrated when a frame carries color.
  bool integrate_color = true;
  // Mesh as frontier the zero crossings that no ray measured from their free side: the free
  // voxel next to the crossing never lay in front of a measured surface (kVoxelFrontBand), the
  // other holds the band behind a surface seen from elsewhere (a thin table top seen from
  // above, carved below by rays passing under it). View selection then goes to measure them.
  // Off: only unseen voxels make frontier (the paper's definition).
  bool unmeasured_surfaces_are_frontier = false;

  float truncation_m() const { return static_cast<float>(truncation_voxels * voxel_size_m); }
  double block_size_m() const { return 8.0 * voxel_size_m; }

  // Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

// Reads a MapConfig from a YAML mapping (keys = field names; bounds as bounds_min_m and
// bounds_max_m, three numbers each), validates ranges and rejects unknown keys (calls finish()).
// Throws vantage::ConfigError with a one-line "<file>:<line>: <key>: expected ..." message.
MapConfig read_map_config(YamlReader& reader);

// The initial free region carved before the first frame (paper §7: a 0.4 m cube around the
// free-flyer; the arm's volume plus elbow room for the WAM). World frame, metres.
struct Sphere {
  Vec3 center_m = Vec3::Zero();
  double radius_m = 0.0;
};
struct FreeRegion {
  std::vector<Aabb> boxes;
  std::vector<Sphere> spheres;

  bool contains(const Vec3& p_W) const {
    for (const Aabb& b : boxes)
      if (b.contains(p_W)) return true;
    for (const Sphere& s : spheres)
      if ((p_W - s.center_m).squaredNorm() <= s.radius_m * s.radius_m) return true;
    return false;
  }
  bool empty() const { return boxes.empty() && spheres.empty(); }
  // A cube of side `side_m` centred on `center_m` (the free-flyer's initial carve).
  static FreeRegion cube(const Vec3& center_m, double side_m) {
    FreeRegion r;
    r.boxes.push_back({center_m.array() - 0.5 * side_m, center_m.array() + 0.5 * side_m});
    return r;
  }
};

}  // namespace vantage::mapping
