#include "vantage/object_modeling/object_model_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace vantage::object_modeling {

using mapping::VoxelIndex;

void ObjectModelConfig::validate() const {
  if (attribution_voxels < 0 || attribution_voxels > 8)
    throw std::invalid_argument("attribution_voxels: expected an integer in [0, 8] (voxels)");
}

namespace {

mapping::MapConfig model_map_config(mapping::MapConfig c) {
  c.threads = 1;  // beside mapping and view selection, in the object modeling thread
  c.integrate_color = false;
  return c;
}

}  // namespace

bool ObjectModelMap::VoxelMask::contains(const VoxelIndex& v) const {
  if (v.x < lo.x || v.y < lo.y || v.z < lo.z || v.x > hi.x || v.y > hi.y || v.z > hi.z)
    return false;
  const std::size_t nx = static_cast<std::size_t>(hi.x - lo.x + 1);
  const std::size_t ny = static_cast<std::size_t>(hi.y - lo.y + 1);
  return bits[(static_cast<std::size_t>(v.z - lo.z) * ny + static_cast<std::size_t>(v.y - lo.y)) *
                  nx +
              static_cast<std::size_t>(v.x - lo.x)] != 0;
}

ObjectModelMap::ObjectModelMap(mapping::MapConfig map_config, ObjectModelConfig config)
    : config_(config),
      voxel_size_m_(map_config.voxel_size_m),
      map_(model_map_config(std::move(map_config))),
      mesher_(1) {
  config_.validate();
}

ObjectModelMap::VoxelMask ObjectModelMap::mask_of(const mapping::LabeledMesh& map_mesh) const {
  VoxelMask m;
  if (map_mesh.info.empty()) return m;
  std::vector<VoxelIndex> voxels;
  voxels.reserve(map_mesh.info.size());
  const std::int32_t big = std::numeric_limits<std::int32_t>::max();
  m.lo = {big, big, big};
  m.hi = {-big, -big, -big};
  for (const mapping::TriangleInfo& t : map_mesh.info) {
    const VoxelIndex v = mapping::cell_of(t.centroid_m.cast<double>(), voxel_size_m_);
    voxels.push_back(v);
    m.lo = {std::min(m.lo.x, v.x), std::min(m.lo.y, v.y), std::min(m.lo.z, v.z)};
    m.hi = {std::max(m.hi.x, v.x), std::max(m.hi.y, v.y), std::max(m.hi.z, v.z)};
  }
  const int r = config_.attribution_voxels;
  m.lo = m.lo - VoxelIndex{r, r, r};
  m.hi = m.hi + VoxelIndex{r, r, r};
  const int nx = m.hi.x - m.lo.x + 1, ny = m.hi.y - m.lo.y + 1, nz = m.hi.z - m.lo.z + 1;
  auto at = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z) * ny + static_cast<std::size_t>(y)) * nx +
           static_cast<std::size_t>(x);
  };
  m.bits.assign(static_cast<std::size_t>(nx) * ny * nz, 0);
  for (const VoxelIndex& v : voxels) m.bits[at(v.x - m.lo.x, v.y - m.lo.y, v.z - m.lo.z)] = 1;
  // Dilation by r in the Chebyshev metric: separable, one axis at a time.
  std::vector<std::uint8_t> line;
  auto dilate_axis = [&](int n_a, auto index) {
    line.resize(static_cast<std::size_t>(n_a));
    const int n_other = static_cast<int>(m.bits.size()) / n_a;
    for (int o = 0; o < n_other; ++o) {
      for (int a = 0; a < n_a; ++a) line[a] = m.bits[index(o, a)];
      for (int a = 0; a < n_a; ++a) {
        std::uint8_t any = 0;
        for (int b = std::max(0, a - r); b <= std::min(n_a - 1, a + r) && !any; ++b) any = line[b];
        m.bits[index(o, a)] = any;
      }
    }
  };
  if (r > 0) {
    dilate_axis(nx, [&](int o, int a) { return at(a, o % ny, o / ny); });
    dilate_axis(ny, [&](int o, int a) { return at(o % nx, a, o / nx); });
    dilate_axis(nz, [&](int o, int a) { return at(o % nx, o / nx, a); });
  }
  return m;
}

std::size_t ObjectModelMap::integrate(const DepthFrame& frame, const ChangeImage& image) {
  const CameraIntrinsics& K = frame.intrinsics;
  if (frame.depth_m.size() != K.pixel_count() || image.width <= 0 || image.height <= 0) return 0;
  attributed_.intrinsics = K;
  attributed_.T_W_C = frame.T_W_C;
  attributed_.stamp_s = frame.stamp_s;
  attributed_.sequence = frame.sequence;
  attributed_.depth_m.assign(frame.depth_m.size(), 0.0f);
  free_only_.assign(frame.depth_m.size(), 0);
  blocks_.clear();
  const int W = K.width_px, H = K.height_px, s = image.stride;
  const double block_m = map_.config().block_size_m();
  auto valid = [&](float z) {
    return std::isfinite(z) && z > 0.0f && z >= K.min_range_m && z <= K.max_range_m;
  };
  auto point_of = [&](int u, int v, float z) {
    return Vec3(frame.T_W_C * (z * Vec3((u - K.cx_px) / K.fx_px, (v - K.cy_px) / K.fy_px, 1.0)));
  };
  auto block_of = [&](const Vec3& p) { return mapping::cell_of(p, block_m); };
  std::size_t count = 0;
  // Pixels with added-evidence (the evaluated pixel nearest each), and the blocks they stand in.
  for (int v = 0; v < H && image.added_pixels > 0; ++v) {
    const int j = std::min(image.height - 1, (v + s / 2) / s);
    for (int u = 0; u < W; ++u) {
      const int i = std::min(image.width - 1, (u + s / 2) / s);
      const std::size_t e = image.index(i, j);
      if (image.kind[e] != PixelChange::kEvidence || !(image.p_added[e] > 0.5f)) continue;
      const std::size_t k = static_cast<std::size_t>(v) * W + u;
      const float z = frame.depth_m[k];
      if (!valid(z)) continue;
      attributed_.depth_m[k] = z;
      ++count;
      blocks_.insert(block_of(point_of(u, v, z)));
    }
  }
  // Their neighbourhood: the band behind a surface and the free space in front of it.
  {
    std::vector<mapping::BlockIndex> seeds(blocks_.begin(), blocks_.end());
    for (const mapping::BlockIndex& b : seeds)
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) blocks_.insert(b + mapping::BlockIndex{dx, dy, dz});
  }
  // Pixels inside the image rectangle of an object's mask box (its eight corners projected; the
  // whole image when a corner is behind the camera): the object's where their point lies in its
  // mask, else free-only (what is seen past the object tells where it is not).
  const Isometry3 T_C_W = frame.T_W_C.inverse();
  const double trunc = map_.config().truncation_m();
  for (const VoxelMask& m : masks_) {
    if (m.bits.empty()) continue;
    const Vec3 lo_m = Vec3(m.lo.x, m.lo.y, m.lo.z) * voxel_size_m_;
    const Vec3 hi_m = Vec3(m.hi.x + 1, m.hi.y + 1, m.hi.z + 1) * voxel_size_m_;
    double umin = std::numeric_limits<double>::infinity(), vmin = umin, umax = -umin, vmax = -umin;
    bool behind = false;
    for (int c = 0; c < 8 && !behind; ++c) {
      const Vec3 corner_W((c & 1) ? hi_m.x() : lo_m.x(), (c & 2) ? hi_m.y() : lo_m.y(),
                          (c & 4) ? hi_m.z() : lo_m.z());
      const Vec3 p_C = T_C_W * corner_W;
      if (p_C.z() < 1e-3) {
        behind = true;
        break;
      }
      const Eigen::Vector2d uv = K.project(p_C);
      umin = std::min(umin, uv.x());
      umax = std::max(umax, uv.x());
      vmin = std::min(vmin, uv.y());
      vmax = std::max(vmax, uv.y());
    }
    int u0 = 0, u1 = W - 1, v0 = 0, v1 = H - 1;
    if (!behind) {
      if (umax < 0.0 || vmax < 0.0 || umin > W - 1.0 || vmin > H - 1.0) continue;
      u0 = std::max(0, static_cast<int>(std::floor(umin)));
      u1 = std::min(W - 1, static_cast<int>(std::ceil(umax)));
      v0 = std::max(0, static_cast<int>(std::floor(vmin)));
      v1 = std::min(H - 1, static_cast<int>(std::ceil(vmax)));
    }
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const std::size_t k = static_cast<std::size_t>(v) * W + u;
        const float z = frame.depth_m[k];
        if ((attributed_.depth_m[k] != 0.0f && !free_only_[k]) || !valid(z)) continue;
        attributed_.depth_m[k] = z;
        if (m.contains(mapping::cell_of(point_of(u, v, z), voxel_size_m_))) {
          free_only_[k] = 0;
          ++count;
        } else {
          free_only_[k] = 1;
        }
      }
    // The box's blocks, out to the truncation round it.
    const mapping::BlockIndex blo = block_of(lo_m - Vec3::Constant(trunc));
    const mapping::BlockIndex bhi = block_of(hi_m + Vec3::Constant(trunc));
    for (std::int32_t bz = blo.z; bz <= bhi.z; ++bz)
      for (std::int32_t by = blo.y; by <= bhi.y; ++by)
        for (std::int32_t bx = blo.x; bx <= bhi.x; ++bx) blocks_.insert({bx, by, bz});
  }
  if (count > 0) {
    block_list_.assign(blocks_.begin(), blocks_.end());
    // The hash set's order is not the map's concern, but the integration's candidates follow it:
    // sorted, the same frames give the same map.
    std::sort(block_list_.begin(), block_list_.end(),
              [](const mapping::BlockIndex& a, const mapping::BlockIndex& b) {
                return std::tie(a.z, a.y, a.x) < std::tie(b.z, b.y, b.x);
              });
    (void)map_.integrate(attributed_, {.free_only = free_only_, .blocks = block_list_});
  }
  return count;
}

void ObjectModelMap::update_models(std::vector<ObjectModel>& objects) {
  masks_.clear();
  masks_.reserve(objects.size());
  for (const ObjectModel& o : objects) masks_.push_back(mask_of(o.map_mesh));
  const mapping::LabeledMesh& mesh = mesher_.update(map_.snapshot());
  std::vector<std::vector<std::uint32_t>> triangles(objects.size());
  const std::size_t n = objects.size();
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const mapping::TriangleInfo& info = mesh.info[t];
    if (info.label != mapping::TriangleLabel::kSurface) continue;
    const VoxelIndex v = mapping::cell_of(info.centroid_m.cast<double>(), voxel_size_m_);
    for (std::size_t o = 0; o < n; ++o)
      if (masks_[o].contains(v)) {
        triangles[o].push_back(static_cast<std::uint32_t>(t));
        break;
      }
  }
  for (std::size_t o = 0; o < objects.size(); ++o) objects[o].mesh = submesh(mesh, triangles[o]);
}

}  // namespace vantage::object_modeling
