#include "vantage/view_selection/info_gain_valuation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace vantage::view_selection {

namespace {

// The run's camera at another image size, with the same field of view.
CameraIntrinsics render_intrinsics(const CameraIntrinsics& camera, const InfoGainOptions& o) {
  if (o.width_px < 1 || o.height_px < 1) {
    throw std::invalid_argument("info-gain: width_px and height_px must be >= 1");
  }
  camera.validate();
  CameraIntrinsics k = camera;
  const double sx = static_cast<double>(o.width_px) / camera.width_px;
  const double sy = static_cast<double>(o.height_px) / camera.height_px;
  k.width_px = o.width_px;
  k.height_px = o.height_px;
  k.fx_px = camera.fx_px * sx;
  k.fy_px = camera.fy_px * sy;
  // Pixel centres at integers: scale about the half-pixel offset.
  k.cx_px = (camera.cx_px + 0.5) * sx - 0.5;
  k.cy_px = (camera.cy_px + 0.5) * sy - 0.5;
  return k;
}

}  // namespace

InfoGainValuation::InfoGainValuation(const CameraIntrinsics& camera, InfoGainOptions options)
    : camera_(render_intrinsics(camera, options)), options_(options) {}

void InfoGainValuation::sync_scene(const mapping::LabeledMesh& mesh) {
  const std::size_t nv = mesh.vertices_m.size(), nt = mesh.triangles.size();
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  static_assert(sizeof(mesh.triangles[0]) == 3 * sizeof(std::uint32_t));
  const bool same = caster_.vertex_count() == nv && caster_.triangle_count() == nt &&
                    (nv == 0 || std::memcmp(caster_.vertex_data(), mesh.vertices_m.data(),
                                            nv * sizeof(Eigen::Vector3f)) == 0) &&
                    (nt == 0 || std::memcmp(caster_.index_data(), mesh.triangles.data(),
                                            nt * sizeof(mesh.triangles[0])) == 0);
  if (!same) {
    caster_.set_mesh(mesh.vertices_m, mesh.triangles);
    ++scene_builds_;
  }
  // Labels change without geometry (a surface crossing becoming a frontier one moves a vertex,
  // but a label alone may flip): always refresh them.
  frontier_.resize(nt);
  frontier_count_ = 0;
  for (std::size_t i = 0; i < nt; ++i) {
    frontier_[i] = i < mesh.info.size() && mesh.info[i].label == mapping::TriangleLabel::kFrontier;
    frontier_count_ += frontier_[i];
  }
  // Bounding spheres of the frontier triangles, grouped by the cell of their first vertex.
  struct Box {
    Eigen::Vector3f lo, hi;
  };
  std::unordered_map<std::uint64_t, std::uint32_t> cell_of;
  std::vector<Box> boxes;
  const float inv_cell = 1.0f / kFrontierCellM;
  for (std::size_t i = 0; i < nt; ++i) {
    if (!frontier_[i]) continue;
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3f& a = mesh.vertices_m[t[0]];
    const Eigen::Vector3f& b = mesh.vertices_m[t[1]];
    const Eigen::Vector3f& c = mesh.vertices_m[t[2]];
    std::uint64_t key = 0;
    for (int k = 0; k < 3; ++k) {
      const auto q = static_cast<std::int64_t>(std::floor(a[k] * inv_cell)) + (1 << 20);
      key = (key << 21) | (static_cast<std::uint64_t>(q) & 0x1FFFFF);
    }
    const auto [it, inserted] = cell_of.try_emplace(key, static_cast<std::uint32_t>(boxes.size()));
    if (inserted) boxes.push_back({a, a});
    Box& box = boxes[it->second];
    box.lo = box.lo.cwiseMin(a).cwiseMin(b).cwiseMin(c);
    box.hi = box.hi.cwiseMax(a).cwiseMax(b).cwiseMax(c);
  }
  frontier_spheres_.clear();
  for (const Box& box : boxes) {
    // 0.1 mm more: float rounding of the centre and of the distances below.
    frontier_spheres_.push_back(
        {0.5f * (box.lo + box.hi), 0.5f * (box.hi - box.lo).norm() + 1e-4f});
  }
}

std::int64_t InfoGainValuation::mark_frontier_tiles(const Isometry3& T_W_C, int tiles_x,
                                                    int tiles_y,
                                                    std::vector<std::uint8_t>& tiles) const {
  const CameraIntrinsics& K = camera_;
  const int W = K.width_px, H = K.height_px;
  tiles.assign(static_cast<std::size_t>(tiles_x) * tiles_y, 0);
  const Eigen::Matrix3f R_C_W = T_W_C.linear().transpose().cast<float>();
  const Eigen::Vector3f o = T_W_C.translation().cast<float>();
  const float fx = static_cast<float>(K.fx_px), fy = static_cast<float>(K.fy_px);
  const float cx = static_cast<float>(K.cx_px), cy = static_cast<float>(K.cy_px);
  const float min_z = static_cast<float>(K.min_range_m), max_z = static_cast<float>(K.max_range_m);
  for (const FrontierSphere& s : frontier_spheres_) {
    const Eigen::Vector3f p = R_C_W * (s.center_W - o);
    const float r = s.radius_m;
    if (p.z() + r < min_z || p.z() - r > max_z) continue;  // no hit there would count
    if (p.z() - r < 1e-3f) {  // reaches the camera plane: no bounded projection
      std::fill(tiles.begin(), tiles.end(), 1);
      break;
    }
    // Every point of the sphere has x / z between these (and y / z likewise).
    const float z_near = p.z() - r, z_far = p.z() + r;
    const float x_lo = std::min((p.x() - r) / z_near, (p.x() - r) / z_far);
    const float x_hi = std::max((p.x() + r) / z_near, (p.x() + r) / z_far);
    const float y_lo = std::min((p.y() - r) / z_near, (p.y() - r) / z_far);
    const float y_hi = std::max((p.y() + r) / z_near, (p.y() + r) / z_far);
    // Pixels whose centre ray lies in that range, one more on each side for rounding.
    const int u0 = std::max(0, static_cast<int>(std::floor(cx + fx * x_lo)) - 1);
    const int u1 = std::min(W - 1, static_cast<int>(std::ceil(cx + fx * x_hi)) + 1);
    const int v0 = std::max(0, static_cast<int>(std::floor(cy + fy * y_lo)) - 1);
    const int v1 = std::min(H - 1, static_cast<int>(std::ceil(cy + fy * y_hi)) + 1);
    if (u0 > u1 || v0 > v1) continue;
    for (int ty = v0 / kTile; ty <= v1 / kTile; ++ty)
      for (int tx = u0 / kTile; tx <= u1 / kTile; ++tx) tiles[ty * tiles_x + tx] = 1;
  }
  std::int64_t pixels = 0;
  for (int ty = 0; ty < tiles_y; ++ty)
    for (int tx = 0; tx < tiles_x; ++tx)
      if (tiles[ty * tiles_x + tx])
        pixels += std::min(kTile, W - tx * kTile) * std::min(kTile, H - ty * kTile);
  return pixels;
}

std::int64_t InfoGainValuation::frontier_pixels(const Isometry3& T_W_C,
                                                std::int64_t need_more_than) const {
  const CameraIntrinsics& K = camera_;
  const int W = K.width_px, H = K.height_px;
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  // Only the tiles that some frontier sphere projects into can see frontier.
  thread_local std::vector<std::uint8_t> tiles;
  std::int64_t remaining = mark_frontier_tiles(T_W_C, tiles_x, tiles_y, tiles);
  if (remaining <= need_more_than) return 0;  // cannot exceed it
  const Eigen::Matrix3f R = T_W_C.linear().cast<float>();
  const Eigen::Vector3f o = T_W_C.translation().cast<float>();
  const float fx_inv = static_cast<float>(1.0 / K.fx_px),
              fy_inv = static_cast<float>(1.0 / K.fy_px);
  const float cx = static_cast<float>(K.cx_px), cy = static_cast<float>(K.cy_px);
  const float min_z = static_cast<float>(K.min_range_m);
  RayPacket16 rays;
  HitPacket16 hits;
  rays.org_x.fill(o.x());
  rays.org_y.fill(o.y());
  rays.org_z.fill(o.z());
  rays.t_min.fill(0.0f);
  // The direction has optical z = 1, so t is the z-depth: nothing beyond the range is measured.
  rays.t_max.fill(static_cast<float>(K.max_range_m));
  std::int64_t count = 0;
  std::uint64_t cast = 0;
  for (int ty = 0; ty < tiles_y; ++ty) {
    const int v0 = ty * kTile;
    float yc[kTile];
    for (int r = 0; r < kTile; ++r) yc[r] = (static_cast<float>(v0 + r) - cy) * fy_inv;
    std::int64_t row_pixels = 0;
    for (int tx = 0; tx < tiles_x; ++tx) {
      if (!tiles[ty * tiles_x + tx]) continue;
      const int u0 = tx * kTile;
      for (int i = 0; i < 16; ++i) {
        const int du = i & 3, dv = i >> 2;
        const float x = (static_cast<float>(u0 + du) - cx) * fx_inv, y = yc[dv];
        rays.valid[i] = (u0 + du < W && v0 + dv < H) ? -1 : 0;
        rays.dir_x[i] = R(0, 0) * x + R(0, 1) * y + R(0, 2);
        rays.dir_y[i] = R(1, 0) * x + R(1, 1) * y + R(1, 2);
        rays.dir_z[i] = R(2, 0) * x + R(2, 1) * y + R(2, 2);
      }
      caster_.intersect16(rays, hits, true);
      for (int i = 0; i < 16; ++i) {
        const std::uint32_t p = hits.primitive[i];
        count += rays.valid[i] && p != kNoHit && frontier_[p] && hits.t[i] >= min_z;
      }
      row_pixels += std::min(kTile, W - u0) * std::min(kTile, H - v0);
    }
    remaining -= row_pixels;
    cast += static_cast<std::uint64_t>(row_pixels);
    if (count + remaining <= need_more_than) break;  // cannot exceed it any more
  }
  rays_.fetch_add(cast, std::memory_order_relaxed);
  return count;
}

void InfoGainValuation::best_per_target(const ValuationInput& input,
                                        std::span<const std::uint8_t> render,
                                        std::vector<TargetBest>& best) {
  if (input.mesh == nullptr) {
    throw std::invalid_argument("info-gain: the labeled mesh of the map is required");
  }
  sync_scene(*input.mesh);
  best.assign(input.targets.size(), TargetBest{});
  if (frontier_count_ == 0) {
    // Nothing to see: every count is 0; the first flagged candidate of a target stands for it.
    for (std::size_t t = 0; t < input.targets.size(); ++t) {
      for (std::uint32_t c = input.candidate_begin[t]; c < input.candidate_begin[t + 1]; ++c) {
        if (render[c]) {
          best[t].candidate = c;
          break;
        }
      }
    }
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, input.targets.size(), 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t t = range.begin(); t < range.end(); ++t) {
          TargetBest b;
          for (std::uint32_t c = input.candidate_begin[t]; c < input.candidate_begin[t + 1]; ++c) {
            if (!render[c]) continue;
            // The first flagged candidate is always counted in full (need_more_than = -1).
            const std::int64_t n =
                frontier_pixels(input.candidates[c].T_W_C,
                                b.candidate == kNoCandidate ? -1 : std::int64_t{b.pixels});
            if (b.candidate == kNoCandidate || n > b.pixels) {
              b.pixels = static_cast<std::uint32_t>(n);
              b.candidate = c;
            }
          }
          best[t] = b;
        }
      });
}

void InfoGainValuation::evaluate(const ValuationInput& input, std::span<double> values) {
  // Nearest targets first: the pose distance (eq. 1) of each target's nearest candidate.
  nearest_me_.resize(input.targets.size());
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, input.targets.size(), 64),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t t = range.begin(); t < range.end(); ++t) {
          double d = std::numeric_limits<double>::infinity();
          for (std::uint32_t c = input.candidate_begin[t]; c < input.candidate_begin[t + 1]; ++c) {
            d = std::min(
                d, input.robot.view_distance_me(input.T_W_C_start, input.candidates[c].T_W_C));
          }
          nearest_me_[t] = d;
        }
      });
  order_targets(input, nearest_me_, order_);
  take_targets(
      input, order_,
      [&](std::uint32_t c) {
        return !options_.feasible_only || candidate_feasible(input, c, spheres_);
      },
      render_);
  best_per_target(input, render_, best_);
  std::uint32_t max_pixels = 0;
  for (const TargetBest& b : best_) max_pixels = std::max(max_pixels, b.pixels);
  for (std::size_t t = 0; t < input.targets.size(); ++t) {
    values[t] = max_pixels == 0 ? 0.0 : static_cast<double>(best_[t].pixels) / max_pixels;
  }
  count_evaluation(input.candidates.size(),
                   static_cast<std::size_t>(std::count(render_.begin(), render_.end(), 1)));
}

}  // namespace vantage::view_selection
