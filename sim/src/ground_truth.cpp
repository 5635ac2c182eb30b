#include "vantage/sim/ground_truth.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "vantage/common/ray_caster.hpp"

namespace vantage::sim {

namespace {

// Roberts' R2 sequence constants (1/g, 1/g^2 with g the plastic number).
constexpr double kR2a = 0.7548776662466927;
constexpr double kR2b = 0.5698402909980532;

void sample_object(const SceneObject& object, std::int32_t index, double density,
                   std::vector<SurfaceSample>& out) {
  const TriangleMesh& m = object.mesh_W;
  double carry = 0.0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const double area = m.area(t);
    if (!(area > 0.0)) continue;
    const double wanted = area * density + carry;
    const auto count = static_cast<long>(std::floor(wanted));
    carry = wanted - static_cast<double>(count);
    const Vec3 n = m.normal(t);
    const Vec3& a = m.vertices[m.triangles[t][0]];
    const Vec3 ab = m.vertices[m.triangles[t][1]] - a;
    const Vec3 ac = m.vertices[m.triangles[t][2]] - a;
    for (long k = 0; k < count; ++k) {
      double u = std::fmod(0.5 + kR2a * static_cast<double>(k), 1.0);
      double v = std::fmod(0.5 + kR2b * static_cast<double>(k), 1.0);
      if (u + v > 1.0) {
        u = 1.0 - u;
        v = 1.0 - v;
      }
      out.push_back({a + u * ab + v * ac, n, index, false});
    }
  }
}

// Unit view directions in a frame whose z is the surface normal: the normal, then rings.
std::vector<Vec3> local_directions(const GroundTruthParams& p) {
  std::vector<Vec3> dirs{Vec3::UnitZ()};
  for (int ring = 1; ring <= p.incidence_rings; ++ring) {
    const double theta = p.max_incidence_rad * ring / p.incidence_rings;
    const int count =
        std::max(3, static_cast<int>(std::lround(static_cast<double>(p.ring_directions) * ring /
                                                 p.incidence_rings)));
    const double phase = 0.5 * ring;  // stagger rings
    for (int k = 0; k < count; ++k) {
      const double phi = phase + 2.0 * std::numbers::pi * k / count;
      dirs.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                        std::cos(theta));
    }
  }
  return dirs;
}

}  // namespace

GroundTruth::GroundTruth(const Scene& scene, GroundTruthParams params)
    : params_(std::move(params)) {
  if (!(params_.samples_per_m2 > 0.0)) {
    throw std::invalid_argument("GroundTruth: samples_per_m2 must be > 0");
  }
  if (!(params_.voxel_size_m > 0.0)) {
    throw std::invalid_argument("GroundTruth: voxel_size_m must be > 0");
  }
  if (!(params_.robot_radius_m >= 0.0) || !(params_.max_range_m > params_.min_range_m)) {
    throw std::invalid_argument("GroundTruth: robot_radius_m >= 0 and max_range_m > min_range_m");
  }
  double total_area = 0.0;
  for (const SceneObject& o : scene.objects) total_area += o.mesh_W.total_area();
  samples_.reserve(static_cast<std::size_t>(total_area * params_.samples_per_m2) +
                   scene.objects.size() + 1);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    sample_object(scene.objects[i], static_cast<std::int32_t>(i), params_.samples_per_m2, samples_);
  }

  const RayCaster caster(scene.triangles());
  const std::vector<Vec3> dirs_local = local_directions(params_);
  std::vector<double> distances;
  for (double d : params_.candidate_distances_m) {
    distances.push_back(std::clamp(d, params_.min_range_m + 1e-3, params_.max_range_m - 1e-3));
  }
  const double radius = params_.robot_radius_m;
  const Aabb bounds = scene.bounds;
  constexpr double kLift_m = 1e-4;  // start rays off the surface they leave
  const double max_distance = *std::max_element(distances.begin(), distances.end());
  auto is_observable = [&](const SurfaceSample& s) {
    const Vec3& n = s.normal_W;
    // Orthonormal frame (e1, e2, n).
    const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 e1 = n.cross(helper).normalized();
    const Vec3 e2 = n.cross(e1);
    const Vec3 origin = s.point_W + kLift_m * n;
    // A face in contact with another solid (the floor under a cabinet, the bottom of an object
    // standing on it): the ray would start inside that solid, and a candidate inside it too would
    // see no face in between.
    // (Not its own solid: a primitive's faceted mesh lies inside its analytic shape.)
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const SceneObject& o = scene.objects[i];
      if (static_cast<std::int32_t>(i) != s.object && !o.is_room() &&
          o.bounds_W.contains(origin, 0.0) && o.contains(origin, 0.0)) {
        return false;
      }
    }
    for (const Vec3& dl : dirs_local) {
      const Vec3 dir = dl.x() * e1 + dl.y() * e2 + dl.z() * n;
      // One ray per direction: candidates at or beyond its first hit are blocked.
      double blocked_at = -1.0;  // not cast yet
      for (double d : distances) {
        const Vec3 c = s.point_W + d * dir;
        if (!bounds.contains(c, -radius)) continue;
        if (blocked_at < 0.0) {
          const RayHit hit = caster.intersect(origin, dir, 0.0, max_distance);
          blocked_at = hit.hit() ? hit.t : std::numeric_limits<double>::infinity();
        }
        if (d >= blocked_at) continue;
        if (radius > 0.0 && caster.any_within(c, radius)) continue;
        return true;
      }
    }
    return false;
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples_.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        samples_[i].observable = is_observable(samples_[i]);
                      }
                    });
  observable_.reserve(static_cast<std::size_t>(
      std::count_if(samples_.begin(), samples_.end(), [](const auto& s) { return s.observable; })));
  for (const SurfaceSample& s : samples_) {
    if (s.observable) observable_.push_back(s);
  }
  observable_count_ = observable_.size();
  if (!params_.keep_all_samples) std::vector<SurfaceSample>().swap(samples_);

  if (!params_.compute_free_space) return;
  // Free space.
  const double v = params_.voxel_size_m;
  const double clearance = params_.free_clearance_voxels * v;
  const Vec3 extent = bounds.size_m();
  const int nx = static_cast<int>(std::floor(extent.x() / v + 1e-9));
  const int ny = static_cast<int>(std::floor(extent.y() / v + 1e-9));
  const int nz = static_cast<int>(std::floor(extent.z() / v + 1e-9));
  bool has_room = false;
  Aabb room;
  std::vector<const SceneObject*> solids;
  for (const SceneObject& o : scene.objects) {
    if (o.is_room()) {
      has_room = true;
      room.min_m = o.T_W_O.translation() - 0.5 * o.size_m;
      room.max_m = o.T_W_O.translation() + 0.5 * o.size_m;
    } else {
      solids.push_back(&o);
    }
  }
  // Surfaces at exactly the clearance count as within it; 1 um absorbs float rounding in Embree.
  constexpr double kEps = 1e-6;
  free_n_ = {std::max(nx, 0), std::max(ny, 0), std::max(nz, 0)};
  free_origin_ = bounds.min_m;
  const std::size_t cells = static_cast<std::size_t>(free_n_[0]) * free_n_[1] * free_n_[2];
  free_bits_.assign((cells + 63) / 64, 0);
  // One slice per z, its bits collected apart (a slice starts on a word boundary only when
  // nx * ny is a multiple of 64), then merged in order.
  const std::size_t per_slice = static_cast<std::size_t>(free_n_[0]) * free_n_[1];
  std::vector<std::vector<std::uint64_t>> slices(static_cast<std::size_t>(free_n_[2]));
  tbb::parallel_for(0, free_n_[2], [&](int k) {
    std::vector<std::uint64_t>& slice = slices[static_cast<std::size_t>(k)];
    slice.assign((per_slice + 63) / 64, 0);
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const Vec3 p = free_cell_center(i, j, k);
        if (has_room && !room.contains(p, -(clearance + kEps))) continue;
        bool near_object = false, inside = false;
        for (const SceneObject* o : solids) {
          if (!o->bounds_W.contains(p, clearance + kEps)) continue;
          near_object = true;
          if (o->contains(p, 0.0)) {
            inside = true;
            break;
          }
        }
        if (inside) continue;
        if (near_object && caster.any_within(p, clearance + kEps)) continue;
        const std::size_t b = static_cast<std::size_t>(j) * nx + i;
        slice[b >> 6] |= std::uint64_t{1} << (b & 63);
      }
    }
  });
  free_count_ = 0;
  for (std::size_t k = 0; k < slices.size(); ++k) {
    for (std::size_t w = 0; w < slices[k].size(); ++w) {
      for (std::uint64_t bits = slices[k][w]; bits != 0; bits &= bits - 1) {
        const std::size_t b =
            k * per_slice + w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
        free_bits_[b >> 6] |= std::uint64_t{1} << (b & 63);
        ++free_count_;
      }
    }
    std::vector<std::uint64_t>().swap(slices[k]);
  }
}

double GroundTruth::surface_coverage(
    const std::function<bool(const Vec3&, const Vec3&)>& observed) const {
  if (observable_.empty()) return 1.0;
  std::size_t count = 0;
  for (const SurfaceSample& s : observable_) count += observed(s.point_W, s.normal_W) ? 1 : 0;
  return static_cast<double>(count) / static_cast<double>(observable_.size());
}

double GroundTruth::free_space_completeness(
    const std::function<bool(const Vec3&)>& known_free) const {
  if (free_count_ == 0) return 1.0;
  std::size_t count = 0;
  for_each_free_voxel([&](const Vec3& p) { count += known_free(p) ? 1 : 0; });
  return static_cast<double>(count) / static_cast<double>(free_count_);
}

void GroundTruth::restrict_observable(const std::vector<char>& keep) {
  if (keep.size() != observable_.size()) {
    throw std::invalid_argument("GroundTruth::restrict_observable: one flag per observable sample");
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < observable_.size(); ++i) {
    if (keep[i]) observable_[kept++] = observable_[i];
  }
  observable_.resize(kept);
  observable_count_ = kept;
}

std::size_t mark_samples_seen(const GroundTruth& truth, const RayCaster& scene,
                              std::span<const Isometry3> T_W_C, const CameraIntrinsics& K,
                              std::vector<char>& seen) {
  const std::vector<SurfaceSample>& samples = truth.observable_samples();
  if (seen.size() != samples.size()) seen.assign(samples.size(), 0);
  const double cos_max = std::cos(truth.params().max_incidence_rad);
  std::size_t marked = 0;
  ImageHits hits;
  std::vector<std::uint32_t> open;  // samples not seen yet
  for (std::uint32_t i = 0; i < samples.size(); ++i)
    if (!seen[i]) open.push_back(i);
  for (const Isometry3& T : T_W_C) {
    if (open.empty()) break;
    scene.render(T, K, K.max_range_m * 2.0, hits, /*parallel=*/true);
    const Isometry3 T_C_W = T.inverse();
    const Vec3 cam_W = T.translation();
    std::vector<char> now(open.size(), 0);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, open.size(), 1024),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t k = range.begin(); k != range.end(); ++k) {
            const SurfaceSample& s = samples[open[k]];
            const Vec3 p_C = T_C_W * s.point_W;
            const double z = p_C.z();
            if (z < K.min_range_m || z > K.max_range_m) continue;
            const Vec3 to_cam = cam_W - s.point_W;
            const double dist = to_cam.norm();
            const double cosine = s.normal_W.dot(to_cam) / dist;
            if (cosine < cos_max || cosine <= 0.0) continue;
            const double u = K.fx_px * p_C.x() / z + K.cx_px, v = K.fy_px * p_C.y() / z + K.cy_px;
            const int ui = static_cast<int>(std::floor(u + 0.5)),
                      vi = static_cast<int>(std::floor(v + 0.5));
            if (ui < 0 || vi < 0 || ui >= K.width_px || vi >= K.height_px) continue;
            const float hit_z = hits.z_m[static_cast<std::size_t>(vi) * K.width_px + ui];
            // A pixel's footprint at depth z is z / f; a slanted surface spreads it by 1 / cos.
            const double tolerance = std::max(0.005, 1.5 * z / K.fx_px / std::max(cosine, 0.2));
            if (hit_z > 0.0f && static_cast<double>(hit_z) < z - tolerance) continue;
            now[k] = 1;
          }
        });
    std::size_t w = 0;
    for (std::size_t k = 0; k < open.size(); ++k) {
      if (now[k]) {
        seen[open[k]] = 1;
        ++marked;
      } else {
        open[w++] = open[k];
      }
    }
    open.resize(w);
  }
  return marked;
}

}  // namespace vantage::sim
