// bench_object_modeling: geodesic distances on the SIMENV2 map mesh at 2 cm from the surface
// triangles of the scene's moved objects (the likely-changed triangles of paper §7.3): the heat
// method (object_modeling::HeatGeodesics, CHOLMOD) side by side with Dijkstra over mesh edges
// (dijkstra_vertex_distances) on the same mesh and sources, in the same process.
//
// The map: vantage::sim::DepthCamera (640 x 480, f = 525 px, 0.5-4.0 m, no noise) rendering
// config/scenes/simenv2.yaml from kFrames poses around the room (a yaw sweep around the room's
// centre at the start pose's height, pitch alternating between 0.1 and 0.6 rad down), integrated
// into a mapping::TsdfMap at voxel_size_m 0.02 and meshed by the IncrementalMesher (as the view
// selection component does). Then kExtraFrames more frames (a second sweep, half a step off), each
// integrated and re-meshed incrementally: the "one more frame" meshes. Sources: the surface
// triangles whose centroid lies inside a moved object (pillar_left, pillar_right, beam, ball)
// inflated by kSourceInflation_m. All frames are rendered and meshes built before any timing.
// Measured (wall clock, medians; the machine is shared and noisy, compare as ratios):
// - cold: HeatGeodesics::clear_cache() then compute (max_distance_m = kMaxDistance_m, the
//   shipped object_modeling.geodesic_max_distance_m, and unrestricted);
// - update after one more frame: compute on each extra frame's mesh with the caches of the
//   previous mesh (kMaxDistance_m: geodesic_update_ms; and unrestricted);
// - same mesh again (factors reused), and after moving a few vertices (same pattern: numeric
//   refactorization only);
// - the same updates with the two factorizations one after the other (parallel_factorization
//   off), and with max_distance_m 0.05, 0.25 and 0.5 (the cost against the domain's size);
// - Dijkstra on the same meshes and sources, with the same cut-off.
// dijkstra_over_heat_time_ratio = Dijkstra within kMaxDistance_m / geodesic_update_ms, on the
// same meshes. Accuracy on the real mesh (no exact distances there): heat / Dijkstra per vertex
// within kMaxDistance_m (Dijkstra overestimates, so below 1 is expected), and the §7.3 score
// (frontier triangles within 3 cm) by each.
// Change detection: kFrames SIMENV2 frames (640 x 480) against a 2 cm SIMENV0 background map made
// from the same sweep; ChangeDetector::detect and ChangeGrid::integrate per frame, with a grid
// snapshot after each as the component takes (change_detection_ms: both, the component's cost per
// frame before segmentation; medians over the frames with evidence).
// `--supernodal` runs every heat-method measurement with CHOLMOD's supernodal factorization.
// Ends with the `summary: <key> = <value>` lines.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "sweep_frames.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/object_modeling/change_detection.hpp"
#include "vantage/object_modeling/change_grid.hpp"
#include "vantage/object_modeling/geodesic.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

namespace {

using namespace vantage;
using perf::Clock;
using perf::median;
using perf::ms_since;
namespace om = object_modeling;

constexpr int kFrames = 24;                  // the map before the timed updates
constexpr int kExtraFrames = 9;              // one more frame each: the update samples
constexpr double kSourceInflation_m = 0.03;  // 1.5 voxels: the mesh lies within a voxel
// The shipped range of view selection's D_m (object_modeling.geodesic_max_distance_m).
constexpr double kMaxDistance_m = 0.25;
constexpr int kRepeats = 5;  // repetitions of the cold / warm measurements

// Surface triangles whose centroid lies inside a moved object, inflated.
std::vector<std::uint32_t> likely_changed(const sim::Scene& scene, const mapping::LabeledMesh& m) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t t = 0; t < m.size(); ++t) {
    if (m.info[t].label != mapping::TriangleLabel::kSurface) continue;
    const Vec3 c = m.info[t].centroid_m.cast<double>();
    for (const sim::SceneObject& o : scene.objects) {
      if (o.moved && o.contains(c, -kSourceInflation_m)) {
        out.push_back(t);
        break;
      }
    }
  }
  return out;
}

struct Sample {
  mapping::LabeledMesh mesh;
  std::vector<std::uint32_t> sources;
};

struct Fixture {
  sim::Scene scene;
  Sample final_map;           // after kFrames
  std::vector<Sample> extra;  // after each extra frame
};

const Fixture& fixture() {
  static const std::unique_ptr<Fixture> f = [] {
    auto out = std::make_unique<Fixture>();
    out->scene = sim::load_scene(perf::source_file("config/scenes/simenv2.yaml"));
    const std::vector<DepthFrame> frames = perf::sweep_frames(out->scene, kFrames, 0.6, 0.0);
    const std::vector<DepthFrame> more = perf::sweep_frames(out->scene, kExtraFrames, 0.6, 0.5);
    mapping::MapConfig config;
    config.voxel_size_m = 0.02;
    config.bounds_m = out->scene.bounds;
    config.threads = 2;
    config.max_integration_range_m = 4.0;
    mapping::TsdfMap map(config);
    map.carve_free(mapping::FreeRegion::cube(out->scene.start_pose.translation(), 0.4));
    for (const DepthFrame& frame : frames) (void)map.integrate(frame);
    mapping::IncrementalMesher mesher(2);
    out->final_map.mesh = mesher.update(map.snapshot());
    out->final_map.sources = likely_changed(out->scene, out->final_map.mesh);
    for (const DepthFrame& frame : more) {
      (void)map.integrate(frame);
      Sample s;
      s.mesh = mesher.update(map.snapshot());
      s.sources = likely_changed(out->scene, s.mesh);
      out->extra.push_back(std::move(s));
    }
    return out;
  }();
  return *f;
}

// `--supernodal`: every heat-method measurement with CHOLMOD's supernodal factorization (BLAS)
// instead of simplicial LDL^T.
bool g_supernodal = false;

// Unrestricted (no cap).
om::HeatGeodesicsConfig full_config() {
  om::HeatGeodesicsConfig c;
  c.supernodal = g_supernodal;
  return c;
}

om::HeatGeodesicsConfig restricted_config() {
  om::HeatGeodesicsConfig c = full_config();
  c.max_distance_m = kMaxDistance_m;
  return c;
}

void BM_HeatCold(benchmark::State& state, om::HeatGeodesicsConfig config) {
  const Sample& s = fixture().final_map;
  om::HeatGeodesics heat(config);
  for (auto _ : state) {
    heat.clear_cache();
    benchmark::DoNotOptimize(heat.compute(s.mesh, s.sources).vertex_m.data());
  }
}

void BM_HeatSameMesh(benchmark::State& state, om::HeatGeodesicsConfig config) {
  const Sample& s = fixture().final_map;
  om::HeatGeodesics heat(config);
  (void)heat.compute(s.mesh, s.sources);
  for (auto _ : state) benchmark::DoNotOptimize(heat.compute(s.mesh, s.sources).vertex_m.data());
}

void BM_Dijkstra(benchmark::State& state, double max_distance_m) {
  const Sample& s = fixture().final_map;
  for (auto _ : state) {
    benchmark::DoNotOptimize(om::dijkstra_vertex_distances(s.mesh.vertices_m, s.mesh.triangles,
                                                           s.sources, max_distance_m)
                                 .data());
  }
}

// `count` vertices 0.3 to 0.6 m from the sources moved by 1 mm along z: the same pattern, the
// same domain (the sources stay), other values.
std::vector<Eigen::Vector3f> moved_vertices(const Sample& s, const std::vector<double>& distance_m,
                                            int count) {
  std::vector<Eigen::Vector3f> v = s.mesh.vertices_m;
  for (std::size_t k = 0; k < v.size() && count > 0; k += 97) {
    if (distance_m[k] > 0.3 && distance_m[k] < 0.6) {
      v[k].z() += 0.001f;
      --count;
    }
  }
  return v;
}

struct Timing {
  std::vector<double> total, setup, assembly, analysis, heat_factor, poisson_factor, solves,
      gradient, output;
  void add(const om::HeatGeodesicsStats& s) {
    total.push_back(s.total_ms);
    setup.push_back(s.setup_ms);
    assembly.push_back(s.assembly_ms);
    analysis.push_back(s.analysis_ms);
    heat_factor.push_back(s.heat_factor_ms);
    poisson_factor.push_back(s.poisson_factor_ms);
    solves.push_back(s.heat_solve_ms + s.poisson_solve_ms);
    gradient.push_back(s.gradient_ms);
    output.push_back(s.output_ms);
  }
  void print(const char* name) const {
    std::printf(
        "%-40s %9.2f = setup %.2f + assembly %.2f + analysis %.2f + factor heat %.2f | "
        "Poisson %.2f + solves %.2f + gradient %.2f + output %.2f\n",
        name, median(total), median(setup), median(assembly), median(analysis), median(heat_factor),
        median(poisson_factor), median(solves), median(gradient), median(output));
  }
};

void print_summary() {
  const Fixture& f = fixture();
  const Sample& s = f.final_map;
  std::printf(
      "\nSIMENV2 map mesh at 2 cm: %zu vertices, %zu triangles (%zu frontier), %zu sources\n",
      s.mesh.vertices_m.size(), s.mesh.size(), s.mesh.count(mapping::TriangleLabel::kFrontier),
      s.sources.size());

  // Cold starts.
  Timing cold_restricted, cold_full;
  om::HeatGeodesicsStats restricted_stats, full_stats;
  {
    om::HeatGeodesics heat(restricted_config()), full(full_config());
    for (int i = 0; i < kRepeats; ++i) {
      heat.clear_cache();
      (void)heat.compute(s.mesh, s.sources);
      cold_restricted.add(heat.last_stats());
      full.clear_cache();
      (void)full.compute(s.mesh, s.sources);
      cold_full.add(full.last_stats());
    }
    restricted_stats = heat.last_stats();
    full_stats = full.last_stats();
  }
  std::printf(
      "domain within %.1f m: %zu vertices, %zu triangles, %zu components; unrestricted: "
      "%zu vertices, %zu triangles, %zu components; %zu degenerate triangles, %zu filled "
      "vertices\n",
      kMaxDistance_m, restricted_stats.solved_vertices, restricted_stats.solved_triangles,
      restricted_stats.components, full_stats.solved_vertices, full_stats.solved_triangles,
      full_stats.components, full_stats.degenerate_triangles, full_stats.filled_vertices);

  // Same mesh again; moved vertices (pattern unchanged).
  Timing same_restricted, moved_restricted;
  {
    om::HeatGeodesics heat(restricted_config());
    (void)heat.compute(s.mesh, s.sources);
    for (int i = 0; i < kRepeats; ++i) {
      (void)heat.compute(s.mesh, s.sources);
      same_restricted.add(heat.last_stats());
    }
    const std::vector<Eigen::Vector3f> moved[2] = {moved_vertices(s, heat.distances().vertex_m, 10),
                                                   s.mesh.vertices_m};
    for (int i = 0; i < kRepeats; ++i) {
      (void)heat.compute(moved[i % 2], s.mesh.triangles, s.sources);
      moved_restricted.add(heat.last_stats());
    }
  }

  // One more frame each: the realistic update. Also how much of the domain (the vertices within
  // the cap) the frame changed: the share of its vertex positions not in the previous mesh's
  // domain.
  Timing update_restricted, update_full;
  std::vector<double> dijkstra_restricted_ms, dijkstra_full_ms, domain_changed;
  std::size_t analyses = 0, reused = 0;
  {
    om::HeatGeodesics heat(restricted_config()), full(full_config());
    const auto domain = [&heat](const mapping::LabeledMesh& m) {
      std::set<std::array<float, 3>> positions;
      for (std::size_t v = 0; v < m.vertices_m.size(); ++v)
        if (std::isfinite(heat.distances().vertex_m[v]))
          positions.insert({m.vertices_m[v].x(), m.vertices_m[v].y(), m.vertices_m[v].z()});
      return positions;
    };
    (void)heat.compute(s.mesh, s.sources);
    std::set<std::array<float, 3>> previous = domain(s.mesh);
    (void)full.compute(s.mesh, s.sources);
    for (const Sample& e : f.extra) {
      (void)heat.compute(e.mesh, e.sources);
      update_restricted.add(heat.last_stats());
      analyses += heat.last_stats().symbolic_analyses;
      reused += heat.last_stats().reused_factorizations;
      std::set<std::array<float, 3>> now = domain(e.mesh);
      std::size_t changed = 0;
      for (const auto& p : now) changed += !previous.count(p);
      domain_changed.push_back(100.0 * changed / std::max<std::size_t>(1, now.size()));
      previous = std::move(now);
      (void)full.compute(e.mesh, e.sources);
      update_full.add(full.last_stats());
      auto t0 = Clock::now();
      benchmark::DoNotOptimize(om::dijkstra_vertex_distances(e.mesh.vertices_m, e.mesh.triangles,
                                                             e.sources, kMaxDistance_m)
                                   .data());
      dijkstra_restricted_ms.push_back(ms_since(t0));
      t0 = Clock::now();
      benchmark::DoNotOptimize(
          om::dijkstra_vertex_distances(e.mesh.vertices_m, e.mesh.triangles, e.sources).data());
      dijkstra_full_ms.push_back(ms_since(t0));
    }
  }

  // The same updates with the two factorizations one after the other.
  Timing update_serial;
  {
    om::HeatGeodesicsConfig config = restricted_config();
    config.parallel_factorization = false;
    om::HeatGeodesics heat(config);
    (void)heat.compute(s.mesh, s.sources);
    for (const Sample& e : f.extra) {
      (void)heat.compute(e.mesh, e.sources);
      update_serial.add(heat.last_stats());
    }
  }

  // The update's cost against the size of the domain.
  std::vector<std::pair<double, std::pair<std::vector<double>, std::size_t>>> by_cap;
  for (double cap : {0.05, 0.25, 0.5}) {
    om::HeatGeodesicsConfig config = full_config();
    config.max_distance_m = cap;
    om::HeatGeodesics heat(config);
    (void)heat.compute(s.mesh, s.sources);
    std::vector<double> ms;
    for (const Sample& e : f.extra) {
      (void)heat.compute(e.mesh, e.sources);
      ms.push_back(heat.last_stats().total_ms);
    }
    by_cap.push_back({cap, {ms, heat.last_stats().solved_vertices}});
  }

  // Accuracy against Dijkstra, and the §7.3 score.
  om::HeatGeodesics heat(full_config());
  const std::vector<double> h = heat.compute(s.mesh, s.sources).vertex_m;
  const std::vector<double> d =
      om::dijkstra_vertex_distances(s.mesh.vertices_m, s.mesh.triangles, s.sources);
  std::vector<double> ratio;
  std::size_t heat_above = 0, non_finite = 0;
  for (std::size_t v = 0; v < h.size(); ++v) {
    if (std::isfinite(d[v]) != std::isfinite(h[v])) ++non_finite;
    if (!(d[v] > 0.05) || d[v] > kMaxDistance_m || !std::isfinite(h[v])) continue;
    ratio.push_back(h[v] / d[v]);
    heat_above += h[v] > d[v];
  }
  std::sort(ratio.begin(), ratio.end());
  const auto frontier_within = [&](const std::vector<double>& vertex_m) {
    std::size_t n = 0;
    for (std::size_t t = 0; t < s.mesh.size(); ++t) {
      if (s.mesh.info[t].label != mapping::TriangleLabel::kFrontier) continue;
      const auto& tri = s.mesh.triangles[t];
      n += (vertex_m[tri[0]] + vertex_m[tri[1]] + vertex_m[tri[2]]) / 3.0 <= 0.03;
    }
    return n;
  };
  std::printf(
      "heat / dijkstra per vertex at 5 cm .. %.1f m: p5 %.3f, median %.3f, p95 %.3f; heat above "
      "dijkstra at %.1f %% of %zu vertices; finite in one only: %zu vertices\n",
      kMaxDistance_m, ratio[ratio.size() / 20], ratio[ratio.size() / 2],
      ratio[ratio.size() * 19 / 20], 100.0 * heat_above / ratio.size(), ratio.size(), non_finite);
  std::printf("frontier triangles within 3 cm of a likely-changed one: heat %zu, dijkstra %zu\n",
              frontier_within(h), frontier_within(d));

  std::printf("\n%-40s %9s\n", "heat method (median ms)", "total");
  cold_restricted.print("cold, restricted");
  cold_full.print("cold, unrestricted");
  update_restricted.print("one more frame, restricted");
  update_full.print("one more frame, unrestricted");
  update_serial.print("one more frame, restricted, serial factors");
  same_restricted.print("same mesh again, restricted");
  moved_restricted.print("10 vertices moved 1 mm, restricted");
  std::printf(
      "one more frame, restricted: %zu symbolic analyses, %zu reused factors in %zu updates; the "
      "frame changed %.1f %% (median; %.1f .. %.1f) of the vertices within max_distance\n",
      analyses, reused, f.extra.size(), median(domain_changed),
      *std::min_element(domain_changed.begin(), domain_changed.end()),
      *std::max_element(domain_changed.begin(), domain_changed.end()));
  for (const auto& [cap, t] : by_cap) {
    std::printf("one more frame, max %.2f m: %.2f ms (%zu vertices solved)\n", cap, median(t.first),
                t.second);
  }
  std::printf("dijkstra: %.2f ms within max_distance, %.2f ms unrestricted\n",
              median(dijkstra_restricted_ms), median(dijkstra_full_ms));

  std::printf("summary: geodesic_vertices = %zu\n", s.mesh.vertices_m.size());
  std::printf("summary: geodesic_triangles = %zu\n", s.mesh.size());
  std::printf("summary: geodesic_max_distance_m = %.2f\n", kMaxDistance_m);
  std::printf("summary: geodesic_domain_vertices = %zu\n", restricted_stats.solved_vertices);
  std::printf("summary: geodesic_update_ms = %.3f\n", median(update_restricted.total));
  std::printf("summary: geodesic_update_unrestricted_ms = %.3f\n", median(update_full.total));
  std::printf("summary: geodesic_cold_ms = %.3f\n", median(cold_restricted.total));
  std::printf("summary: geodesic_cold_unrestricted_ms = %.3f\n", median(cold_full.total));
  std::printf("summary: geodesic_same_mesh_ms = %.3f\n", median(same_restricted.total));
  std::printf("summary: geodesic_moved_vertices_ms = %.3f\n", median(moved_restricted.total));
  std::printf("summary: dijkstra_ms = %.3f\n", median(dijkstra_restricted_ms));
  std::printf("summary: dijkstra_over_heat_time_ratio = %.3f\n",
              median(dijkstra_restricted_ms) / median(update_restricted.total));
  std::printf("summary: heat_over_dijkstra_distance_median = %.3f\n", ratio[ratio.size() / 2]);

  // Change detection: SIMENV2 frames (640 x 480) against a SIMENV0 background map at 2 cm,
  // detection and fusion per frame, as the object modeling component runs them.
  const sim::Scene background_scene =
      sim::load_scene(perf::source_file("config/scenes/simenv0.yaml"));
  mapping::MapConfig config;
  config.voxel_size_m = 0.02;
  config.truncation_voxels = 2;
  config.bounds_m = background_scene.bounds;
  config.threads = 2;
  mapping::TsdfMap background_map(config);
  background_map.carve_free(
      mapping::FreeRegion::cube(background_scene.start_pose.translation(), 0.4));
  for (const DepthFrame& frame : perf::sweep_frames(background_scene, kFrames, 0.6, 0.0))
    (void)background_map.integrate(frame);
  // The sweep's cameras stand closer to each other than the camera's 0.5 m minimum range: views
  // from a wider circle, looking in, observe the free space around them (else every ray of the
  // frames below first meets the unseen space there, and says nothing).
  {
    const sim::DepthCamera camera(background_scene);
    const Vec3 c(background_scene.bounds.center_m().x(), background_scene.bounds.center_m().y(),
                 background_scene.start_pose.translation().z());
    for (int i = 0; i < kFrames; ++i) {
      const double yaw = 2.0 * M_PI * i / kFrames;
      const Vec3 p = c + Vec3(0.75 * std::cos(yaw), 0.75 * std::sin(yaw), 0.0);
      DepthFrame frame;
      camera.render(optical_from_body(make_pose(p, Vec3(0.0, 0.35, yaw + M_PI))), frame);
      frame.stamp_s = 10.0 + 0.1 * i;
      (void)background_map.integrate(frame);
    }
  }
  auto background = std::make_shared<const om::BackgroundModel>(background_map.snapshot());
  std::printf("background: %zu blocks, mesh %zu triangles (%zu frontier)\n",
              background->map().block_count(), background->mesh().size(),
              background->mesh().count(mapping::TriangleLabel::kFrontier));
  om::ChangeDetector detector(background, om::ChangeDetectionConfig{});
  om::ChangeGridConfig grid_config;
  grid_config.voxel_size_m = 0.02;
  grid_config.bounds_m = background_scene.bounds;
  om::ChangeGrid grid(grid_config);
  std::vector<double> detect_ms, fuse_ms, total_ms;
  std::size_t added = 0, evidence = 0, frames_with_evidence = 0;
  for (const DepthFrame& frame : perf::sweep_frames(f.scene, kFrames, 0.6, 0.25)) {
    const auto t0 = Clock::now();
    const om::ChangeImage& image = detector.detect(frame);
    const double detect = ms_since(t0);
    const auto t1 = Clock::now();
    grid.integrate(frame, image);
    const double fuse = ms_since(t1), total = ms_since(t0);
    // As the component does after every frame (untimed): the next frame then copies the blocks
    // it changes (copy-on-write), as it does in a run.
    (void)grid.snapshot();
    added += image.added_pixels;
    evidence += image.evidence_pixels;
    // Frames the background has not seen at all cost a render and nothing else: not counted.
    if (image.evidence_pixels == 0) continue;
    ++frames_with_evidence;
    detect_ms.push_back(detect);
    fuse_ms.push_back(fuse);
    total_ms.push_back(total);
  }
  std::printf(
      "change detection: %d SIMENV2 frames against SIMENV0 (%zu with evidence: the medians'), %zu "
      "pixels with evidence, %zu likely added\n",
      kFrames, frames_with_evidence, evidence, added);
  std::printf("summary: change_detect_ms = %.3f\n", median(detect_ms));
  std::printf("summary: change_fusion_ms = %.3f\n", median(fuse_ms));
  std::printf("summary: change_detection_ms = %.3f\n", median(total_ms));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--supernodal") {
      g_supernodal = true;
      std::copy(argv + i + 1, argv + argc, argv + i);
      --argc;
      --i;
    }
  }
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  (void)fixture();
  benchmark::RegisterBenchmark("heat/cold/restricted", BM_HeatCold, restricted_config())
      ->Unit(benchmark::kMillisecond)
      ->Iterations(3);
  benchmark::RegisterBenchmark("heat/cold/unrestricted", BM_HeatCold, full_config())
      ->Unit(benchmark::kMillisecond)
      ->Iterations(3);
  benchmark::RegisterBenchmark("heat/same_mesh/restricted", BM_HeatSameMesh, restricted_config())
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("dijkstra/restricted", BM_Dijkstra, kMaxDistance_m)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("dijkstra/unrestricted", BM_Dijkstra,
                               std::numeric_limits<double>::infinity())
      ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  return 0;
}
