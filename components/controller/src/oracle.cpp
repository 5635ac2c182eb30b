#include "vantage/controller/oracle.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "vantage/common/file_io.hpp"
#include "vantage/common/ray_caster.hpp"
#include "vantage/controller/plot_svg.hpp"
#include "vantage/sim/ground_truth.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/view_selection/free_space_grid.hpp"
#include "vantage/view_selection/tour.hpp"

namespace vantage::controller {

namespace {

constexpr double kRotationWeight = 0.5;  // eq. 1

// The true scene as view selection's map queries: free wherever the ball is clear of every
// surface and outside every solid; nothing is unseen. It never changes (for FreeSpaceGrid's cache).
class TrueSceneMap final : public view_selection::MapQueries {
 public:
  TrueSceneMap(const sim::Scene& scene, const RayCaster& caster, double voxel_m)
      : scene_(scene), caster_(caster), voxel_m_(voxel_m) {}
  double voxel_size_m() const override { return voxel_m_; }
  Aabb bounds_m() const override { return scene_.bounds; }
  bool is_unseen(const Vec3&) const override { return false; }
  bool is_ball_free(const Vec3& c, double r) const override {
    if (!scene_.bounds.contains(c - Vec3::Constant(r)) ||
        !scene_.bounds.contains(c + Vec3::Constant(r)))
      return false;
    if (caster_.any_within(c, r)) return false;
    return std::none_of(scene_.objects.begin(), scene_.objects.end(),
                        [&](const sim::SceneObject& o) { return o.contains(c); });
  }
  view_selection::SegmentHit cast_segment(const Vec3& a, const Vec3& b) const override {
    const Vec3 d = b - a;
    const double len = d.norm();
    if (len <= 0.0) return view_selection::SegmentHit::kClear;
    return caster_.occluded(a, d / len, 0.0, len) ? view_selection::SegmentHit::kSurface
                                                  : view_selection::SegmentHit::kClear;
  }
  std::shared_ptr<const MapQueries> retain() const override {
    return std::shared_ptr<const MapQueries>(this, [](const MapQueries*) {});  // outlives the grid
  }
  bool changed_regions_since(const MapQueries&, std::vector<Aabb>&) const override {
    return true;  // nothing ever changes
  }

 private:
  const sim::Scene& scene_;
  const RayCaster& caster_;
  double voxel_m_;
};

// Which samples a view observes. Samples are bucketed in cubes of kBucket_m; a view visits only
// the buckets that its range and its viewing cone can reach.
class Observer {
 public:
  static constexpr double kBucket_m = 0.5;

  Observer(const std::vector<sim::SurfaceSample>& samples, const RayCaster& caster,
           const CameraIntrinsics& camera, double max_incidence_rad, const Aabb& bounds)
      : samples_(samples),
        caster_(caster),
        camera_(camera),
        cos_max_incidence_(std::cos(max_incidence_rad)),
        origin_(bounds.min_m) {
    for (int a = 0; a < 3; ++a)
      n_[a] = std::max(1, static_cast<int>(std::ceil(bounds.size_m()[a] / kBucket_m)));
    buckets_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
    for (std::uint32_t i = 0; i < samples_.size(); ++i)
      buckets_[bucket_of(samples_[i].point_W)].push_back(i);
    // Half the image diagonal's angle: a bucket outside this cone (widened by its own angular
    // radius) holds nothing the camera sees.
    const double hx = std::max(camera.cx_px, camera.width_px - camera.cx_px) / camera.fx_px;
    const double hy = std::max(camera.cy_px, camera.height_px - camera.cy_px) / camera.fy_px;
    half_diagonal_rad_ = std::atan(std::hypot(hx, hy));
  }

  // Calls f(i) for every sample i that the view T_W_C observes.
  template <class F>
  void for_each_observed(const Isometry3& T_W_C, F&& f) const {
    const Isometry3 T_C_W = T_W_C.inverse();
    const Vec3 cam = T_W_C.translation();
    const Vec3 forward = T_W_C.linear().col(2);
    const double bucket_radius = 0.5 * std::sqrt(3.0) * kBucket_m;
    for (int k = 0; k < n_[2]; ++k)
      for (int j = 0; j < n_[1]; ++j)
        for (int i = 0; i < n_[0]; ++i) {
          const std::vector<std::uint32_t>& bucket =
              buckets_[(static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i];
          if (bucket.empty()) continue;
          const Vec3 c = origin_ + kBucket_m * Vec3(i + 0.5, j + 0.5, k + 0.5);
          const Vec3 d = c - cam;
          const double dist = d.norm();
          if (dist - bucket_radius > camera_.max_range_m) continue;
          if (dist > bucket_radius) {
            const double off_axis = std::acos(std::clamp(forward.dot(d) / dist, -1.0, 1.0));
            if (off_axis - std::asin(bucket_radius / dist) > half_diagonal_rad_) continue;
          }
          for (std::uint32_t s : bucket) {
            if (observes(T_C_W, cam, samples_[s])) f(s);
          }
        }
  }

 private:
  std::size_t bucket_of(const Vec3& p) const {
    int c[3];
    for (int a = 0; a < 3; ++a)
      c[a] =
          std::clamp(static_cast<int>(std::floor((p[a] - origin_[a]) / kBucket_m)), 0, n_[a] - 1);
    return (static_cast<std::size_t>(c[2]) * n_[1] + c[1]) * n_[0] + c[0];
  }
  bool observes(const Isometry3& T_C_W, const Vec3& cam, const sim::SurfaceSample& s) const {
    const Vec3 p_C = T_C_W * s.point_W;
    if (p_C.z() < camera_.min_range_m || p_C.z() > camera_.max_range_m) return false;
    const Eigen::Vector2d uv = camera_.project(p_C);
    if (uv.x() < 0.0 || uv.y() < 0.0 || uv.x() >= camera_.width_px || uv.y() >= camera_.height_px)
      return false;
    const Vec3 to_cam = cam - s.point_W;
    const double dist = to_cam.norm();
    if (s.normal_W.dot(to_cam) < cos_max_incidence_ * dist) return false;
    // Lifted off the surface so that the sample's own face does not occlude it.
    return !caster_.occluded(s.point_W + 1e-3 * s.normal_W, to_cam / dist, 0.0, dist - 2e-3);
  }

  const std::vector<sim::SurfaceSample>& samples_;
  const RayCaster& caster_;
  const CameraIntrinsics& camera_;
  double cos_max_incidence_;
  Vec3 origin_;
  int n_[3] = {1, 1, 1};
  std::vector<std::vector<std::uint32_t>> buckets_;
  double half_diagonal_rad_ = 0.0;
};

}  // namespace

OracleResult compute_oracle(const RunConfig& config, const OracleConfig& oc) {
  const sim::Scene scene = sim::load_scene(config.require_scene());
  const CameraIntrinsics& camera = config.camera;
  sim::GroundTruthParams gp;
  gp.samples_per_m2 = oc.samples_per_m2;
  gp.robot_radius_m = config.robot_radius_m;
  gp.min_range_m = camera.min_range_m;
  gp.max_range_m = camera.max_range_m;
  gp.compute_free_space = false;
  const sim::GroundTruth truth(scene, gp);
  const std::vector<sim::SurfaceSample>& samples = truth.observable_samples();
  const RayCaster caster(scene.triangles());
  const Observer observer(samples, caster, camera, gp.max_incidence_rad, scene.bounds);
  OracleResult r;
  r.samples = samples.size();

  // 2. Candidate views.
  const TrueSceneMap truth_map(scene, caster, oc.grid_cell_m);
  const double radius = config.robot_radius_m;
  const Aabb& b = scene.bounds;
  std::vector<Isometry3> candidates;
  for (double z : oc.heights_m) {
    if (z < b.min_m.z() + radius || z > b.max_m.z() - radius) continue;
    for (double y = b.min_m.y() + 0.5 * oc.position_step_m; y < b.max_m.y();
         y += oc.position_step_m)
      for (double x = b.min_m.x() + 0.5 * oc.position_step_m; x < b.max_m.x();
           x += oc.position_step_m) {
        const Vec3 p(x, y, z);
        if (!truth_map.is_ball_free(p, radius)) continue;
        for (int yaw = 0; yaw < 8; ++yaw)
          for (double pitch : {-0.3, 0.3, 0.9}) {  // body pitch: positive looks down
            candidates.push_back(optical_from_body(make_pose(p, Vec3(0.0, pitch, yaw * M_PI / 4))));
          }
      }
  }
  r.candidate_views = candidates.size();

  // 4. Lazy greedy set cover.
  std::vector<std::uint32_t> gain(candidates.size(), 0);
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t c) {
    observer.for_each_observed(candidates[c], [&](std::uint32_t) { ++gain[c]; });
  });
  std::vector<std::uint8_t> coverable(samples.size(), 0);
  {
    tbb::enumerable_thread_specific<std::vector<std::uint8_t>> local(
        [&] { return std::vector<std::uint8_t>(samples.size(), 0); });
    tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t c) {
      if (gain[c] == 0) return;
      std::vector<std::uint8_t>& l = local.local();
      observer.for_each_observed(candidates[c], [&](std::uint32_t i) { l[i] = 1; });
    });
    for (const auto& l : local)
      for (std::size_t i = 0; i < l.size(); ++i) coverable[i] |= l[i];
  }
  r.coverable_samples = static_cast<std::size_t>(std::count(coverable.begin(), coverable.end(), 1));
  std::vector<std::uint8_t> covered(samples.size(), 0);
  std::size_t covered_count = 0;
  // (gain, -index): ties go to the lower index, so the cover is deterministic.
  std::priority_queue<std::pair<std::uint32_t, std::int64_t>> queue;
  for (std::size_t c = 0; c < candidates.size(); ++c)
    if (gain[c] > 0) queue.emplace(gain[c], -static_cast<std::int64_t>(c));
  std::vector<std::size_t> chosen;
  while (covered_count < r.coverable_samples && !queue.empty()) {
    const auto [bound, neg] = queue.top();
    queue.pop();
    const std::size_t c = static_cast<std::size_t>(-neg);
    std::uint32_t now = 0;
    observer.for_each_observed(candidates[c], [&](std::uint32_t i) { now += !covered[i]; });
    if (now == 0) continue;
    if (!queue.empty() && now < queue.top().first) {
      queue.emplace(now, neg);  // stale: back in with its current gain
      continue;
    }
    chosen.push_back(c);
    observer.for_each_observed(candidates[c], [&](std::uint32_t i) {
      covered_count += !covered[i];
      covered[i] = 1;
    });
  }

  // 5. The tour from the start pose through the chosen views.
  const Isometry3 T_W_C_start = optical_from_body(scene.start_pose);
  std::vector<Isometry3> nodes{T_W_C_start};
  for (std::size_t c : chosen) nodes.push_back(candidates[c]);
  const std::size_t n = nodes.size();
  view_selection::FreeSpaceGrid grid({oc.grid_cell_m, radius});
  std::vector<double> length(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    grid.compute_distances(truth_map, nodes[i].translation());
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const double l = grid.path_length_to(nodes[j].translation());
      // Unreachable through the grid (a view the coarse grid cannot join): its straight line.
      length[i * n + j] =
          std::isfinite(l) ? l : (nodes[i].translation() - nodes[j].translation()).norm();
    }
  }
  view_selection::TourCosts costs{n, std::vector<double>(n * n, 0.0)};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 1; j < n; ++j) {
      if (i == j) continue;
      const double l = 0.5 * (length[i * n + j] + length[j * n + i]);  // the grid is symmetric
      costs.cost[i * n + j] =
          l + kRotationWeight * rotation_angle_rad(nodes[i].linear(), nodes[j].linear());
    }
  const std::vector<std::uint32_t> order = view_selection::plan_tour(costs);
  std::uint32_t at = 0;
  for (std::uint32_t v : order) {
    const double l = 0.5 * (length[at * n + v] + length[v * n + at]);
    r.distance_m += l;
    r.distance_me += costs.at(at, v);
    r.views.push_back(nodes[v]);
    at = v;
  }
  // 6. Time at D_map per T_map, a frame per view.
  r.time_s = (r.distance_me / config.timing.d_map_me + static_cast<double>(r.views.size())) *
             config.timing.t_map_s;
  return r;
}

std::string oracle_json(const RunConfig& config, const OracleResult& r) {
  std::ostringstream os;
  os << "{\n  \"config\": " << json_quoted(config.name) << ",\n  \"samples\": " << r.samples
     << ",\n  \"coverable_samples\": " << r.coverable_samples
     << ",\n  \"candidate_views\": " << r.candidate_views << ",\n  \"views\": " << r.views.size()
     << ",\n  \"distance_m\": " << json_number(r.distance_m)
     << ",\n  \"distance_me\": " << json_number(r.distance_me)
     << ",\n  \"time_s\": " << json_number(r.time_s) << ",\n  \"tour\": [";
  for (std::size_t i = 0; i < r.views.size(); ++i) {
    const Vec3 p = r.views[i].translation();
    const Quat q(r.views[i].linear());
    os << (i ? ",\n    " : "\n    ") << "{\"position_m\": [" << json_number(p.x()) << ", "
       << json_number(p.y()) << ", " << json_number(p.z()) << "], \"q_wxyz\": ["
       << json_number(q.w()) << ", " << json_number(q.x()) << ", " << json_number(q.y()) << ", "
       << json_number(q.z()) << "]}";
  }
  os << "\n  ]\n}\n";
  return os.str();
}

int oracle_command(const std::filesystem::path& config_file,
                   const std::vector<std::string>& overrides, const std::filesystem::path& out_dir,
                   const OracleConfig& oracle, std::ostream& out, std::ostream& err) {
  try {
    if (!(oracle.position_step_m >= 0.05 && oracle.position_step_m <= 5.0)) {
      throw std::invalid_argument("--step: expected a lattice step in 0.05 .. 5 m");
    }
    const RunConfig config = load_run_config(config_file, overrides);
    const OracleResult r = compute_oracle(config, oracle);
    const std::filesystem::path dir =
        out_dir.empty() ? std::filesystem::path("results") / (config.name + "-oracle") : out_dir;
    std::filesystem::create_directories(dir);
    write_file_atomically(dir / "oracle.json", oracle_json(config, r));
    out << "oracle " << config.name << ": " << r.views.size() << " views cover "
        << r.coverable_samples << " of " << r.samples << " observable samples ("
        << r.candidate_views << " candidates); tour " << r.distance_m << " m, " << r.distance_me
        << " m-eq, " << r.time_s
        << " s at D_map / T_map\noracle.json: " << (dir / "oracle.json").string() << "\n";
    return 0;
  } catch (const std::exception& e) {
    err << "vantage oracle: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace vantage::controller
