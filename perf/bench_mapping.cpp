// bench_mapping: the mapping component on one recorded SIMENV1 sequence at 2 cm, side by side with
// OctoMap (Debian's liboctomap-dev) on the same frames, resolution and maximum range, in the same
// process.
//
// Frames: vantage::sim::DepthCamera (640 x 480, f = 525 px, 0.5-4.0 m, no noise) rendering
// config/scenes/simenv1.yaml from a fixed sequence of poses around the scene's start pose (a yaw
// sweep around the room centre with alternating pitch). All frames are rendered before any timing.
// Measured (wall clock, medians over frames):
// - Vantage TsdfMap::integrate, two TBB threads;
// - OctoMap OcTree::insertPointCloud of the frame's valid points (world frame; the point-cloud
//   conversion is not timed) from the camera origin with maxrange = 4.0 m;
// - IncrementalMesher: a full mesh of the final map, and the incremental re-mesh after one frame.
// Ends with the `summary: <key> = <value>` lines.
#include <octomap/OcTree.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "sweep_frames.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

namespace {

using namespace vantage;
using perf::Clock;
using perf::median;
using perf::ms_since;

octomap::Pointcloud to_cloud(const DepthFrame& f) {
  octomap::Pointcloud cloud;
  const CameraIntrinsics& K = f.intrinsics;
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const float d = f.depth_at(u, v);
      if (!(d >= K.min_range_m && d <= K.max_range_m)) continue;
      const Vec3 p = f.T_W_C * K.unproject(u, v, d);
      cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                      static_cast<float>(p.z()));
    }
  return cloud;
}

}  // namespace

int main(int argc, char** argv) {
  // `--mesh-only N`: skip OctoMap and repeat the incremental meshing sequence N times (for
  // profiling the mesher, e.g. under perf record); the summary lines are printed as usual.
  int mesh_repeats = 1;
  bool with_octomap = true;
  if (argc == 3 && std::string(argv[1]) == "--mesh-only") {
    with_octomap = false;
    mesh_repeats = std::max(1, std::atoi(argv[2]));
  } else if (argc != 1) {
    std::fprintf(stderr, "usage: bench_mapping [--mesh-only REPEATS]\n");
    return 2;
  }
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const sim::Scene scene = sim::load_scene(perf::source_file("config/scenes/simenv1.yaml"));
  constexpr int kFrames = 24;
  constexpr int kOctomapFrames =
      6;  // OctoMap takes seconds per frame; the first frames of the same sequence
  const std::vector<DepthFrame> frames = perf::sweep_frames(scene, kFrames, 0.45);

  mapping::MapConfig config;
  config.voxel_size_m = 0.02;
  config.bounds_m = scene.bounds;
  config.threads = 2;
  config.max_integration_range_m = 4.0;

  // --- Vantage integration
  mapping::TsdfMap map(config);
  map.carve_free(mapping::FreeRegion::cube(scene.start_pose.translation(), 0.4));
  std::vector<double> integrate_ms;
  for (const DepthFrame& f : frames) {
    const auto t0 = Clock::now();
    const mapping::IntegrationResult r = map.integrate(f);
    integrate_ms.push_back(ms_since(t0));
    if (!r.ok()) {
      std::fprintf(stderr, "bench_mapping: %s\n",
                   std::string(mapping::to_string(r.status)).c_str());
      return 1;
    }
    (void)map.snapshot();  // as the component does: every frame is published (copy on write)
  }
  const std::vector<double> first_ms(integrate_ms.begin(), integrate_ms.begin() + kOctomapFrames);

  // --- OctoMap on the same first frames
  std::vector<double> octomap_ms = {0.0};
  if (with_octomap) {
    octomap_ms.clear();
    octomap::OcTree tree(config.voxel_size_m);
    for (int i = 0; i < kOctomapFrames; ++i) {
      const octomap::Pointcloud cloud = to_cloud(frames[i]);
      const Vec3 o = frames[i].T_W_C.translation();
      const auto t0 = Clock::now();
      tree.insertPointCloud(cloud, octomap::point3d(o.x(), o.y(), o.z()), 4.0);
      octomap_ms.push_back(ms_since(t0));
    }
    std::printf("octomap: %zu leaf nodes, %.1f MiB\n", tree.getNumLeafNodes(),
                tree.memoryUsage() / 1048576.0);
  }

  // --- Meshing
  const mapping::MapSnapshot final_snapshot = map.snapshot();
  std::vector<double> mesh_full_ms;
  std::size_t triangles = 0, frontier = 0;
  for (int rep = 0; rep < 5; ++rep) {
    mapping::IncrementalMesher mesher(2);
    const auto t0 = Clock::now();
    const mapping::LabeledMesh& m = mesher.update(final_snapshot);
    mesh_full_ms.push_back(ms_since(t0));
    triangles = m.size();
    frontier = m.count(mapping::TriangleLabel::kFrontier);
    if (rep == 4)  // warm: the first repetition also starts the threads
      std::printf("full mesh: %zu pieces computed (%.2f ms), %zu non-empty, stitch %.2f ms\n",
                  mesher.last_stats().remeshed_pieces, mesher.last_stats().remesh_ms,
                  mesher.last_stats().pieces, mesher.last_stats().stitch_ms);
  }
  std::vector<double> mesh_incremental_ms, remesh_ms, stitch_ms;
  for (int repeat = 0; repeat < mesh_repeats; ++repeat) {
    mapping::TsdfMap map2(config);
    map2.carve_free(mapping::FreeRegion::cube(scene.start_pose.translation(), 0.4));
    mapping::IncrementalMesher mesher(2);
    for (int i = 0; i < kFrames; ++i) {
      (void)map2.integrate(frames[i]);
      const mapping::MapSnapshot s = map2.snapshot();
      const auto t0 = Clock::now();
      mesher.update(s);
      const double ms = ms_since(t0);
      if (i == kFrames - 1 && repeat == 0)
        std::printf(
            "last incremental: %zu changed blocks, %zu pieces re-meshed (%.2f ms), stitch %.2f "
            "ms\n",
            mesher.last_stats().changed_blocks, mesher.last_stats().remeshed_pieces,
            mesher.last_stats().remesh_ms, mesher.last_stats().stitch_ms);
      if (i >= kFrames / 2) {
        mesh_incremental_ms.push_back(ms);
        remesh_ms.push_back(mesher.last_stats().remesh_ms);
        stitch_ms.push_back(mesher.last_stats().stitch_ms);
      }
    }
  }
  std::printf(
      "incremental medians: %.3f ms total = %.3f re-mesh + %.3f stitch + the rest (change "
      "detection, releasing the previous snapshot)\n",
      median(mesh_incremental_ms), median(remesh_ms), median(stitch_ms));
  const mapping::MemoryReport mem = final_snapshot.memory();

  std::printf("\n%-44s %10s %10s %10s\n", "benchmark (SIMENV1, 2 cm, 640x480)", "median_ms",
              "min_ms", "max_ms");
  auto row = [](const char* name, const std::vector<double>& v) {
    std::printf("%-44s %10.3f %10.3f %10.3f\n", name, median(v),
                *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end()));
  };
  row("vantage integrate (all frames, 2 threads)", integrate_ms);
  row("vantage integrate (first frames)", first_ms);
  row("octomap insertPointCloud (first frames)", octomap_ms);
  row("vantage mesh full (2 threads)", mesh_full_ms);
  row("vantage mesh incremental after 1 frame", mesh_incremental_ms);
  std::printf("map: %zu blocks, %zu voxels; mesh: %zu triangles (%zu frontier)\n", mem.blocks,
              mem.voxels, triangles, frontier);
  std::printf("summary: integrate_640x480_ms = %.3f\n", median(integrate_ms));
  std::printf("summary: octomap_over_vantage_integrate_ratio = %.1f\n",
              median(octomap_ms) / median(first_ms));
  std::printf("summary: mesh_full_ms = %.3f\n", median(mesh_full_ms));
  std::printf("summary: mesh_incremental_ms = %.3f\n", median(mesh_incremental_ms));
  std::printf("summary: map_bytes_per_voxel = %.2f\n", mem.bytes_per_voxel());
  std::printf("summary: map_mib_simenv1_2cm = %.2f\n", mem.total_bytes() / 1048576.0);
  return 0;
}
