#include "vantage/object_modeling/change_detection.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace vantage::object_modeling {

void ChangeDetectionConfig::validate() const {
  auto require = [](bool ok, const char* field, const char* expected) {
    if (!ok) throw std::invalid_argument(std::string(field) + ": expected " + expected);
  };
  require(std::isfinite(noise.sigma_base_m) && noise.sigma_base_m > 0.0, "sigma_base_m",
          "a number > 0 (m)");
  require(std::isfinite(noise.sigma_quadratic_per_m2) && noise.sigma_quadratic_per_m2 >= 0.0,
          "sigma_quadratic_per_m2", "a number >= 0 (1/m)");
  require(std::isfinite(noise.sigma_offset_m) && noise.sigma_offset_m >= 0.0, "sigma_offset_m",
          "a number >= 0 (m)");
  require(std::isfinite(surface_sigma_voxels) && surface_sigma_voxels >= 0.0,
          "surface_sigma_voxels", "a number >= 0 (voxels)");
  require(std::isfinite(min_cos) && min_cos > 0.0 && min_cos <= 1.0, "min_cos",
          "a number in (0, 1]");
  require(std::isfinite(prior_added) && prior_added > 0.0 && prior_added < 1.0, "prior_added",
          "a probability in (0, 1)");
  require(std::isfinite(prior_removed) && prior_removed > 0.0 && prior_removed < 1.0,
          "prior_removed", "a probability in (0, 1)");
  require(prior_added + prior_removed < 1.0, "prior_added + prior_removed", "less than 1");
  require(pixel_stride >= 1 && pixel_stride <= 16, "pixel_stride", "an integer in [1, 16]");
  require(std::isfinite(same_sigmas) && same_sigmas > 0.0, "same_sigmas", "a number > 0");
  require(std::isfinite(silhouette_tolerance_voxels) && silhouette_tolerance_voxels >= 0.0 &&
              silhouette_tolerance_voxels <= 8.0,
          "silhouette_tolerance_voxels", "a number in [0, 8] (voxels)");
}

BackgroundModel::BackgroundModel(mapping::MapSnapshot map) : map_(std::move(map)) {
  mapping::MeshOptions options;
  options.frontier_on_bounds = true;  // unseen strips on walls that lie on the bounds
  mesh_ = mapping::mesh_whole_map(map_, options);
  caster_.set_mesh(mesh_.vertices_m, mesh_.triangles);
}

ChangePosterior change_posterior(double residual_m, double sigma_m, double range_in_front_m,
                                 double range_behind_m, double prior_added, double prior_removed) {
  const double s = std::max(sigma_m, 1e-6);
  const double r = residual_m / s;
  const double same = std::exp(-0.5 * r * r) / (s * std::sqrt(2.0 * std::numbers::pi));
  const double added =
      residual_m > 0.0 && residual_m <= range_in_front_m ? 1.0 / range_in_front_m : 0.0;
  const double removed =
      residual_m < 0.0 && -residual_m <= range_behind_m ? 1.0 / range_behind_m : 0.0;
  const double a = prior_added * added;
  const double b = prior_removed * removed;
  const double den = a + b + (1.0 - prior_added - prior_removed) * same;
  if (!(den > 0.0)) return {};
  return {a / den, b / den};
}

namespace {

// lo_out[i] / hi_out[i] = the minimum of lo_in / the maximum of hi_in over [i - w, i + w] along
// rows (along_rows) or columns of a width x height image. Directly, one shifted pass per offset:
// every pass runs along contiguous memory (a row, or a whole row against the one d rows away),
// so it vectorizes; for the small windows here (w <= 8) that beats the O(1)-per-pixel van Herk /
// Gil-Werman, whose column pass strides through the image. Rows are spread over the caller's TBB
// arena.
void window_min_max(const std::vector<float>& lo_in, const std::vector<float>& hi_in,
                    std::vector<float>& lo_out, std::vector<float>& hi_out, int width, int height,
                    int w, bool along_rows) {
  lo_out = lo_in;
  hi_out = hi_in;
  const std::size_t W = static_cast<std::size_t>(width);
  tbb::parallel_for(tbb::blocked_range<int>(0, height, 16), [&](const tbb::blocked_range<int>& r) {
    for (int j = r.begin(); j < r.end(); ++j) {
      float* lo = lo_out.data() + j * W;
      float* hi = hi_out.data() + j * W;
      if (along_rows) {
        const float* lo_row = lo_in.data() + j * W;
        const float* hi_row = hi_in.data() + j * W;
        for (std::size_t d = 1; d <= static_cast<std::size_t>(w) && d < W; ++d) {
          for (std::size_t i = 0; i + d < W; ++i) {  // the pixel d to the right
            lo[i] = std::min(lo[i], lo_row[i + d]);
            hi[i] = std::max(hi[i], hi_row[i + d]);
          }
          for (std::size_t i = d; i < W; ++i) {  // and d to the left
            lo[i] = std::min(lo[i], lo_row[i - d]);
            hi[i] = std::max(hi[i], hi_row[i - d]);
          }
        }
      } else {
        for (int d = -w; d <= w; ++d) {
          const int jj = j + d;
          if (d == 0 || jj < 0 || jj >= height) continue;
          const float* lo_row = lo_in.data() + jj * W;
          const float* hi_row = hi_in.data() + jj * W;
          for (std::size_t i = 0; i < W; ++i) {
            lo[i] = std::min(lo[i], lo_row[i]);
            hi[i] = std::max(hi[i], hi_row[i]);
          }
        }
      }
    }
  });
}

// Evaluated pixels with evidence, and those likely added or removed (a row range's, summed).
struct EvidenceCounts {
  std::size_t evidence = 0, added = 0, removed = 0;
  EvidenceCounts operator+(const EvidenceCounts& o) const {
    return {evidence + o.evidence, added + o.added, removed + o.removed};
  }
};

}  // namespace

ChangeDetector::ChangeDetector(std::shared_ptr<const BackgroundModel> background,
                               ChangeDetectionConfig config)
    : background_(std::move(background)), config_(config) {
  if (!background_) throw std::invalid_argument("ChangeDetector: no background model");
  config_.validate();
}

const ChangeImage& ChangeDetector::detect(const DepthFrame& frame) {
  const CameraIntrinsics& K = frame.intrinsics;
  const int s = config_.pixel_stride;
  // The evaluated pixels as a camera of their own: pixel (i, j) of K_s looks along the ray of
  // the frame's pixel (s i, s j).
  CameraIntrinsics K_s = K;
  K_s.width_px = (K.width_px + s - 1) / s;
  K_s.height_px = (K.height_px + s - 1) / s;
  K_s.fx_px = K.fx_px / s;
  K_s.fy_px = K.fy_px / s;
  K_s.cx_px = K.cx_px / s;
  K_s.cy_px = K.cy_px / s;
  // Beyond the sensor's range the background still tells that the ray crossed free space.
  background_->caster().render(frame.T_W_C, K_s, 2.0 * K.max_range_m, hits_);

  ChangeImage& out = image_;
  out.stride = s;
  out.width = K_s.width_px;
  out.height = K_s.height_px;
  const std::size_t n = static_cast<std::size_t>(out.width) * out.height;
  out.kind.assign(n, PixelChange::kNoReading);
  out.p_added.assign(n, 0.0f);
  out.p_removed.assign(n, 0.0f);
  out.background_z_m.assign(n, 0.0f);
  out.measured_z_m.assign(n, 0.0f);
  out.sigma_m.assign(n, 0.0f);
  out.evidence_pixels = out.added_pixels = out.removed_pixels = 0;
  if (frame.depth_m.size() != K.pixel_count()) return out;

  const auto& info = background_->mesh().info;
  const Mat3 R_W_C = frame.T_W_C.linear();
  const double surface_sigma = config_.surface_sigma_voxels * background_->voxel_size_m();
  const DepthNoiseModel& noise = config_.noise;
  auto is_surface = [&](std::size_t k) {
    const std::uint32_t tri = hits_.primitive[k];
    return tri != kNoHit && info[tri].label == mapping::TriangleLabel::kSurface;
  };

  // The window of the silhouette test, from the frame's median depth (of every fourth evaluated
  // pixel in both directions: the window is a whole number of pixels, at most 8).
  std::vector<float>& depths = scratch_;
  depths.clear();
  for (int j = 0; j < out.height; j += 4)
    for (int i = 0; i < out.width; i += 4) {
      const float z = frame.depth_at(s * i, s * j);
      if (std::isfinite(z) && z > 0.0f) depths.push_back(z);
    }
  int w = 0;
  if (!depths.empty()) {
    const auto median = depths.begin() + depths.size() / 2;
    std::nth_element(depths.begin(), median, depths.end());
    w = std::clamp(static_cast<int>(std::lround(K_s.fx_px * config_.silhouette_tolerance_voxels *
                                                background_->voxel_size_m() / *median)),
                   0, 8);
  }
  // Window minimum and maximum of the background's z-depth over surface hits (+inf / -inf
  // elsewhere, so that unseen or empty pixels do not count).
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float>& lo = range_min_;
  std::vector<float>& hi = range_max_;
  lo.resize(n);
  hi.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k < r.end(); ++k) {
                        const bool surface = is_surface(k);
                        lo[k] = surface ? hits_.z_m[k] : inf;
                        hi[k] = surface ? hits_.z_m[k] : -inf;
                      }
                    });
  if (w > 0) {
    window_min_max(lo, hi, scratch_, scratch_hi_, out.width, out.height, w, true);
    window_min_max(scratch_, scratch_hi_, lo, hi, out.width, out.height, w, false);
  }

  // Rows are independent (each writes its own pixels): spread over the caller's TBB arena.
  auto evaluate_rows = [&](const tbb::blocked_range<int>& rows, EvidenceCounts counts) {
    for (int j = rows.begin(); j < rows.end(); ++j)
      for (int i = 0; i < out.width; ++i) {
        const std::size_t k = out.index(i, j);
        const int u = s * i, v = s * j;
        const double z = frame.depth_at(u, v);
        if (!std::isfinite(z) || z <= 0.0 || z < K.min_range_m || z > K.max_range_m) continue;
        out.measured_z_m[k] = static_cast<float>(z);
        out.kind[k] = PixelChange::kUnknown;
        if (!is_surface(k)) continue;
        const std::uint32_t tri = hits_.primitive[k];
        const double z_b = hits_.z_m[k];
        out.background_z_m[k] = static_cast<float>(z_b);
        // Ray length per metre of z-depth, and the angle between the ray and the surface normal.
        const Vec3 d_C((u - K.cx_px) / K.fx_px, (v - K.cy_px) / K.fy_px, 1.0);
        const double ray_per_z = d_C.norm();
        const double cos_n =
            std::abs((R_W_C * d_C).dot(info[tri].normal.cast<double>())) / ray_per_z;
        const double stretch = 1.0 / std::max(cos_n, config_.min_cos);
        const double sz = noise.sigma_m(z) * ray_per_z, szb = noise.sigma_m(z_b) * ray_per_z;
        const double sigma =
            std::sqrt(sz * sz + szb * szb + surface_sigma * surface_sigma * stretch * stretch);
        // The residual outside the window's range of background depths (along the ray). Inside
        // it and off this pixel's own background surface, the ray passes a silhouette that the
        // background places only to a voxel: no evidence either way.
        double residual_z = z_b - z;
        if (z < lo[k]) {
          residual_z = lo[k] - z;
        } else if (z > hi[k]) {
          residual_z = hi[k] - z;
        } else if (std::abs(residual_z) * ray_per_z > config_.same_sigmas * sigma) {
          continue;
        }
        const double in_front = std::max((lo[k] - K.min_range_m) * ray_per_z, sigma);
        const double behind = std::max((K.max_range_m - hi[k]) * ray_per_z, sigma);
        const ChangePosterior p = change_posterior(residual_z * ray_per_z, sigma, in_front, behind,
                                                   config_.prior_added, config_.prior_removed);
        out.kind[k] = PixelChange::kEvidence;
        out.p_added[k] = static_cast<float>(p.p_added);
        out.p_removed[k] = static_cast<float>(p.p_removed);
        out.sigma_m[k] = static_cast<float>(sigma);
        ++counts.evidence;
        counts.added += out.p_added[k] > 0.5f;
        counts.removed += out.p_removed[k] > 0.5f;
      }
    return counts;
  };
  const EvidenceCounts counts =
      tbb::parallel_reduce(tbb::blocked_range<int>(0, out.height, 8), EvidenceCounts{},
                           evaluate_rows, std::plus<EvidenceCounts>());
  out.evidence_pixels = counts.evidence;
  out.added_pixels = counts.added;
  out.removed_pixels = counts.removed;
  return out;
}

}  // namespace vantage::object_modeling
