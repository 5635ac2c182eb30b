// A flat mesh and a change grid over it whose added channel is set by rectangles: the smallest
// inputs of segmentation and of view selection's distance to what changed.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/object_modeling/change_grid.hpp"

namespace vantage::object_modeling::testing {

// A flat n x n cell grid mesh at z = 0, cells of `cell_m`, two triangles per cell (surface).
inline mapping::LabeledMesh flat_mesh(int n, double cell_m) {
  mapping::LabeledMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices_m.emplace_back(static_cast<float>(i * cell_m), static_cast<float>(j * cell_m),
                                0.0f);
  auto vid = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      for (const std::array<std::uint32_t, 3>& t :
           {std::array<std::uint32_t, 3>{vid(i, j), vid(i + 1, j), vid(i + 1, j + 1)},
            std::array<std::uint32_t, 3>{vid(i, j), vid(i + 1, j + 1), vid(i, j + 1)}}) {
        m.triangles.push_back(t);
        mapping::TriangleInfo info;
        info.centroid_m = (m.vertices_m[t[0]] + m.vertices_m[t[1]] + m.vertices_m[t[2]]) / 3.0f;
        info.normal = Eigen::Vector3f::UnitZ();
        info.area_m2 = static_cast<float>(0.5 * cell_m * cell_m);
        m.info.push_back(info);
      }
    }
  m.vertex_colors.assign(m.vertices_m.size(), Rgb8{128, 128, 128});
  return m;
}

// A change grid (1 cm voxels) whose added channel says "changed" (log-odds 3) over the given
// rectangles [x0, x1] x [y0, y1] (m) of the z = 0 plane and "not changed" (-3) elsewhere.
inline ChangeGridSnapshot grid_with(const std::vector<Aabb>& changed, double size_m) {
  ChangeGridConfig c;
  c.voxel_size_m = 0.01;
  c.bounds_m = {Vec3(-0.1, -0.1, -0.1), Vec3(size_m + 0.1, size_m + 0.1, 0.1)};
  auto layer = std::make_shared<ChangeLayer>();
  const int n = static_cast<int>(std::round(size_m / c.voxel_size_m));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      for (int k : {-1, 0}) {
        const mapping::VoxelIndex v{i, j, k};
        const mapping::BlockIndex b = mapping::block_of_voxel(v);
        const ChangeBlock* existing = layer->block(b);
        auto block =
            existing ? std::make_shared<ChangeBlock>(*existing) : std::make_shared<ChangeBlock>();
        block->index = b;
        const Vec3 p((i + 0.5) * 0.01, (j + 0.5) * 0.01, 0.0);
        bool in = false;
        for (const Aabb& a : changed)
          in = in || (p.x() >= a.min_m.x() && p.x() <= a.max_m.x() && p.y() >= a.min_m.y() &&
                      p.y() <= a.max_m.y());
        ChangeVoxel& voxel = block->voxels[mapping::local_linear(v)];
        voxel.added_logodds = in ? 3.0f : -3.0f;
        voxel.added_frame = 1;
        layer->put(std::move(block));
      }
  return ChangeGridSnapshot(c, std::move(layer), 1);
}

// A background map (1 cm voxels) that saw free space over `free` and nothing elsewhere: the
// flat mesh's plane was empty there.
inline mapping::MapSnapshot background_free_over(const std::vector<Aabb>& free, double size_m) {
  mapping::MapConfig c;
  c.voxel_size_m = 0.01;
  c.truncation_voxels = 3;
  c.bounds_m = {Vec3(-0.1, -0.1, -0.1), Vec3(size_m + 0.1, size_m + 0.1, 0.1)};
  c.threads = 1;
  mapping::TsdfMap map(c);
  mapping::FreeRegion region;
  region.boxes = free;
  map.carve_free(region);
  return map.snapshot();
}

inline Aabb rect(double x0, double y0, double x1, double y1) {
  return {Vec3(x0, y0, -1.0), Vec3(x1, y1, 1.0)};
}

}  // namespace vantage::object_modeling::testing
