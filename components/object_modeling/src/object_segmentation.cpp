#include "vantage/object_modeling/object_segmentation.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>

namespace vantage::object_modeling {

void SegmentationConfig::validate() const {
  if (!(likely_changed_probability > 0.0 && likely_changed_probability < 1.0))
    throw std::invalid_argument("likely_changed_probability: expected a probability in (0, 1)");
  if (!(min_object_area_m2 >= 0.0) || !std::isfinite(min_object_area_m2))
    throw std::invalid_argument("min_object_area_m2: expected a number >= 0 (m^2)");
  if (!(min_background_clearance_voxels >= 0.0 && min_background_clearance_voxels <= 4.0))
    throw std::invalid_argument(
        "min_background_clearance_voxels: expected a number in [0, 4] (voxels)");
  if (!(min_removed_width_voxels >= 0.0 && min_removed_width_voxels <= 8.0))
    throw std::invalid_argument("min_removed_width_voxels: expected a number in [0, 8] (voxels)");
}

namespace {

// Union-find over triangle indices, with path halving.
struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the smaller index is the root
  }
};

}  // namespace

std::vector<MeshRegion> connected_regions(const mapping::LabeledMesh& mesh,
                                          const std::vector<std::uint8_t>& selected,
                                          double min_area_m2) {
  const std::size_t nt = mesh.triangles.size();
  DisjointSets sets(nt);
  // The first selected triangle met at each vertex; later ones join its set.
  std::vector<std::uint32_t> first_at_vertex(mesh.vertices_m.size(), kNoHit);
  for (std::uint32_t t = 0; t < nt; ++t) {
    if (!selected[t]) continue;
    for (std::uint32_t v : mesh.triangles[t]) {
      if (first_at_vertex[v] == kNoHit)
        first_at_vertex[v] = t;
      else
        sets.unite(first_at_vertex[v], t);
    }
  }
  std::map<std::uint32_t, MeshRegion> by_root;  // ordered: regions by smallest triangle
  for (std::uint32_t t = 0; t < nt; ++t) {
    if (!selected[t]) continue;
    MeshRegion& r = by_root[sets.find(t)];
    r.triangles.push_back(t);
    const mapping::TriangleInfo& info = mesh.info[t];
    r.area_m2 += info.area_m2;
    r.centroid_m += info.area_m2 * info.centroid_m.cast<double>();
    for (std::uint32_t v : mesh.triangles[t]) {
      const Vec3 p = mesh.vertices_m[v].cast<double>();
      if (r.triangles.size() == 1 && v == mesh.triangles[t][0]) r.bounds_m = {p, p};
      r.bounds_m.min_m = r.bounds_m.min_m.cwiseMin(p);
      r.bounds_m.max_m = r.bounds_m.max_m.cwiseMax(p);
    }
  }
  std::vector<MeshRegion> regions;
  for (auto& [root, r] : by_root) {
    if (r.area_m2 < min_area_m2) continue;
    if (r.area_m2 > 0.0) r.centroid_m /= r.area_m2;
    regions.push_back(std::move(r));
  }
  return regions;
}

double region_width_m(const mapping::LabeledMesh& mesh, const MeshRegion& region) {
  if (region.area_m2 <= 0.0) return 0.0;
  Mat3 covariance = Mat3::Zero();
  // The covariance of the surface as a uniform density: each triangle's own (about its centroid,
  // (1/12) of its vertices' scatter) plus its centroid's offset.
  for (std::uint32_t t : region.triangles) {
    const Vec3 g = mesh.info[t].centroid_m.cast<double>();
    Mat3 own = Mat3::Zero();
    for (std::uint32_t v : mesh.triangles[t]) {
      const Vec3 e = mesh.vertices_m[v].cast<double>() - g;
      own += e * e.transpose();
    }
    const Vec3 d = g - region.centroid_m;
    covariance += mesh.info[t].area_m2 * (own / 12.0 + d * d.transpose());
  }
  covariance /= region.area_m2;
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(covariance, Eigen::EigenvaluesOnly);
  return std::sqrt(12.0 * std::max(0.0, eigen.eigenvalues()(1)));  // ascending: the middle one
}

mapping::LabeledMesh submesh(const mapping::LabeledMesh& mesh,
                             const std::vector<std::uint32_t>& triangles) {
  mapping::LabeledMesh out;
  std::unordered_map<std::uint32_t, std::uint32_t> renumbered;
  renumbered.reserve(triangles.size() * 2);
  const bool colors = mesh.vertex_colors.size() == mesh.vertices_m.size();
  for (std::uint32_t t : triangles) {
    std::array<std::uint32_t, 3> tri;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t v = mesh.triangles[t][i];
      auto [it, fresh] =
          renumbered.try_emplace(v, static_cast<std::uint32_t>(out.vertices_m.size()));
      if (fresh) {
        out.vertices_m.push_back(mesh.vertices_m[v]);
        if (colors) out.vertex_colors.push_back(mesh.vertex_colors[v]);
      }
      tri[i] = it->second;
    }
    out.triangles.push_back(tri);
    out.info.push_back(mesh.info[t]);
  }
  return out;
}

std::vector<std::uint8_t> likely_changed_triangles(const mapping::LabeledMesh& mesh,
                                                   const ChangeGridSnapshot& grid,
                                                   double probability, bool added) {
  // In log-odds, to compare without an exp per triangle.
  const double threshold = std::log(probability / (1.0 - probability));
  std::vector<std::uint8_t> out(mesh.triangles.size(), 0);
  // Above p = 0.5 a triangle needs a warm voxel among the 8 it interpolates: a bitmap of the warm
  // blocks (over their bounding range) rejects the others without touching the grid.
  const std::vector<mapping::BlockIndex>* warm = grid.warm_blocks(added);
  const bool prefilter = warm != nullptr && threshold > 0.0;
  if (prefilter && warm->empty()) return out;
  mapping::BlockIndex lo{0, 0, 0}, hi{-1, -1, -1};
  std::vector<std::uint8_t> bitmap;
  if (prefilter) {
    lo = hi = warm->front();
    for (const mapping::BlockIndex& b : *warm) {
      lo = {std::min(lo.x, b.x), std::min(lo.y, b.y), std::min(lo.z, b.z)};
      hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
    }
    bitmap.assign(static_cast<std::size_t>(hi.x - lo.x + 1) * (hi.y - lo.y + 1) * (hi.z - lo.z + 1),
                  0);
    for (const mapping::BlockIndex& b : *warm)
      bitmap[(static_cast<std::size_t>(b.z - lo.z) * (hi.y - lo.y + 1) + (b.y - lo.y)) *
                 (hi.x - lo.x + 1) +
             (b.x - lo.x)] = 1;
  }
  const double vs = grid.config().voxel_size_m;
  auto warm_near = [&](const Vec3& c) {
    // The blocks of the 8 voxels around c (as ChangeGridSnapshot interpolates).
    const Vec3 g = c / vs - Vec3::Constant(0.5);
    const mapping::VoxelIndex v0{static_cast<std::int32_t>(std::floor(g.x())),
                                 static_cast<std::int32_t>(std::floor(g.y())),
                                 static_cast<std::int32_t>(std::floor(g.z()))};
    const mapping::BlockIndex b0 = mapping::block_of_voxel(v0);
    const mapping::BlockIndex b1 = mapping::block_of_voxel(v0 + mapping::VoxelIndex{1, 1, 1});
    for (std::int32_t z = std::max(b0.z, lo.z); z <= std::min(b1.z, hi.z); ++z)
      for (std::int32_t y = std::max(b0.y, lo.y); y <= std::min(b1.y, hi.y); ++y)
        for (std::int32_t x = std::max(b0.x, lo.x); x <= std::min(b1.x, hi.x); ++x)
          if (bitmap[(static_cast<std::size_t>(z - lo.z) * (hi.y - lo.y + 1) + (y - lo.y)) *
                         (hi.x - lo.x + 1) +
                     (x - lo.x)])
            return true;
    return false;
  };
  for (std::size_t t = 0; t < out.size(); ++t) {
    const mapping::TriangleInfo& info = mesh.info[t];
    if (info.label != mapping::TriangleLabel::kSurface) continue;
    const Vec3 c = info.centroid_m.cast<double>();
    if (prefilter && !warm_near(c)) continue;
    const auto l = added ? grid.added_logodds_at(c) : grid.removed_logodds_at(c);
    out[t] = l && *l > threshold;
  }
  return out;
}

ObjectSegmenter::ObjectSegmenter(SegmentationConfig config) : config_(config) {
  config_.validate();
}

Segmentation ObjectSegmenter::segment(const mapping::LabeledMesh& mesh,
                                      const ChangeGridSnapshot& grid,
                                      const mapping::MapSnapshot& background_map) {
  Segmentation out;
  out.likely_changed =
      likely_changed_triangles(mesh, grid, config_.likely_changed_probability, /*added=*/true);
  const double clearance_m =
      config_.min_background_clearance_voxels * background_map.voxel_size_m();
  for (std::size_t t = 0; t < out.likely_changed.size(); ++t) {
    if (!out.likely_changed[t]) continue;
    const auto sdf = background_map.sdf_at(mesh.info[t].centroid_m.cast<double>());
    out.likely_changed[t] = sdf && *sdf >= clearance_m;
  }
  out.likely_changed_triangles =
      static_cast<std::size_t>(std::count(out.likely_changed.begin(), out.likely_changed.end(), 1));
  std::vector<MeshRegion> regions =
      connected_regions(mesh, out.likely_changed, config_.min_object_area_m2);

  // Each region's voxels, and its overlap with each previous object.
  const double vs = grid.config().voxel_size_m;
  std::vector<std::vector<mapping::VoxelIndex>> region_voxels(regions.size());
  std::vector<std::tuple<std::size_t, std::size_t, std::uint32_t>> overlaps;  // (count, region, id)
  for (std::size_t r = 0; r < regions.size(); ++r) {
    std::map<std::uint32_t, std::size_t> counts;
    for (std::uint32_t t : regions[r].triangles) {
      const mapping::VoxelIndex v = mapping::cell_of(mesh.info[t].centroid_m.cast<double>(), vs);
      region_voxels[r].push_back(v);
      if (auto it = previous_voxels_.find(v); it != previous_voxels_.end()) ++counts[it->second];
    }
    for (const auto& [id, count] : counts) overlaps.emplace_back(count, r, id);
  }
  // Greedy by overlap (largest first; ties by region, then id): each id and region used once.
  std::sort(overlaps.begin(), overlaps.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
    return std::tie(std::get<1>(a), std::get<2>(a)) < std::tie(std::get<1>(b), std::get<2>(b));
  });
  std::vector<std::uint32_t> region_id(regions.size(), 0);
  std::map<std::uint32_t, bool> id_taken;
  for (const auto& [count, r, id] : overlaps) {
    if (region_id[r] != 0 || id_taken[id]) continue;
    region_id[r] = id;
    id_taken[id] = true;
  }
  for (std::uint32_t& id : region_id)
    if (id == 0) id = next_id_++;

  previous_voxels_.clear();
  std::vector<std::size_t> order(regions.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return region_id[a] < region_id[b]; });
  out.triangle_object.assign(mesh.triangles.size(), -1);
  // Regions are vertex-connected components, so a vertex belongs to one object at most.
  std::vector<std::int32_t> vertex_object(mesh.vertices_m.size(), -1);
  for (std::size_t r : order) {
    ObjectModel object;
    object.id = region_id[r];
    object.map_mesh = submesh(mesh, regions[r].triangles);
    const auto index = static_cast<std::int32_t>(out.objects.size());
    for (std::uint32_t t : regions[r].triangles) {
      out.triangle_object[t] = index;
      for (std::uint32_t v : mesh.triangles[t]) vertex_object[v] = index;
    }
    for (const mapping::VoxelIndex& v : region_voxels[r])
      previous_voxels_.try_emplace(v, object.id);
    object.region = std::move(regions[r]);
    out.objects.push_back(std::move(object));
  }
  // The map's frontier triangles that share a vertex with each object (once per object).
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.info[t].label != mapping::TriangleLabel::kFrontier) continue;
    const auto& tri = mesh.triangles[t];
    const std::int32_t a = vertex_object[tri[0]], b = vertex_object[tri[1]],
                       c = vertex_object[tri[2]];
    if (a >= 0) ++out.objects[a].frontier_triangles;
    if (b >= 0 && b != a) ++out.objects[b].frontier_triangles;
    if (c >= 0 && c != a && c != b) ++out.objects[c].frontier_triangles;
  }
  return out;
}

std::vector<MeshRegion> ObjectSegmenter::removed_regions(
    const BackgroundModel& background, const ChangeGridSnapshot& grid,
    const mapping::MapSnapshot& current_map) const {
  const mapping::LabeledMesh& background_mesh = background.mesh();
  const mapping::MapSnapshot& background_map = background.map();
  std::vector<std::uint8_t> removed = likely_changed_triangles(
      background_mesh, grid, config_.likely_changed_probability, /*added=*/false);
  const double voxel = current_map.voxel_size_m();
  for (std::size_t t = 0; t < removed.size(); ++t) {
    if (!removed[t]) continue;
    const Vec3 c = background_mesh.info[t].centroid_m.cast<double>();
    const mapping::VoxelIndex v = background_map.voxel_index(c);
    const mapping::TsdfVoxel* bv = background_map.voxel(v);
    const bool measured = (bv && (bv->flags & mapping::kVoxelFrontBand)) ||
                          background_map.face_neighbour_has_front_band(v);
    const auto sdf = current_map.sdf_at(c);
    removed[t] = measured && sdf && *sdf > voxel;
  }
  std::vector<MeshRegion> regions =
      connected_regions(background_mesh, removed, config_.min_object_area_m2);
  const double min_width_m = config_.min_removed_width_voxels * background_map.voxel_size_m();
  std::erase_if(regions, [&](const MeshRegion& r) {
    return region_width_m(background_mesh, r) < min_width_m;
  });
  return regions;
}

}  // namespace vantage::object_modeling
