// bench_sim: the simulated depth camera (Embree, rtcIntersect16 on 4x4 tiles) on a full
// 640 x 480 frame of SIMENV2 with one and two TBB threads, plus ground-truth construction.
// Prints `summary: render_640x480_ms = X` (two threads, median) and
// `summary: render_mrays_per_s = X` (two threads) after the benchmark table.
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "bench_util.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/ground_truth.hpp"
#include "vantage/sim/scene.hpp"

namespace {

using namespace vantage;

std::filesystem::path scene_file(const char* name) {
  return perf::source_file(std::filesystem::path("config/scenes") / name);
}

struct Fixture {
  sim::Scene scene = sim::load_scene(scene_file("simenv2.yaml"));
  sim::DepthCamera camera{scene};
  Isometry3 T_W_C = optical_from_body(scene.start_pose);
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_RenderSimenv2_640x480(benchmark::State& state) {
  Fixture& f = fixture();
  const int threads = static_cast<int>(state.range(0));
  tbb::task_arena arena(threads);
  DepthFrame frame;
  arena.execute([&] { f.camera.render(f.T_W_C, frame); });
  for (auto _ : state) {
    arena.execute([&] { f.camera.render(f.T_W_C, frame); });
    benchmark::DoNotOptimize(frame.depth_m.data());
  }
  const double rays = static_cast<double>(frame.depth_m.size());
  state.counters["Mrays/s"] =
      benchmark::Counter(rays * 1e-6 * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(f.scene.triangles().triangles.size());
}
BENCHMARK(BM_RenderSimenv2_640x480)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_GroundTruthSimenv1(benchmark::State& state) {
  const sim::Scene scene = sim::load_scene(scene_file("simenv1.yaml"));
  sim::GroundTruthParams p;
  p.voxel_size_m = static_cast<double>(state.range(0)) / 100.0;
  std::size_t free = 0, observable = 0;
  for (auto _ : state) {
    const sim::GroundTruth gt(scene, p);
    free = gt.free_voxel_count();
    observable = gt.observable_count();
  }
  state.counters["free_voxels"] = static_cast<double>(free);
  state.counters["observable_samples"] = static_cast<double>(observable);
}
BENCHMARK(BM_GroundTruthSimenv1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();

// Median frame time with two threads, measured directly for the summary line.
void print_summary() {
  Fixture& f = fixture();
  tbb::task_arena arena(2);
  DepthFrame frame;
  std::vector<double> ms;
  arena.execute([&] { f.camera.render(f.T_W_C, frame); });
  for (int i = 0; i < 101; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    arena.execute([&] { f.camera.render(f.T_W_C, frame); });
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  const double median = ms[ms.size() / 2];
  std::printf("summary: render_640x480_ms = %.3f\n", median);
  std::printf("summary: render_mrays_per_s = %.1f\n",
              static_cast<double>(frame.depth_m.size()) / (median * 1e-3) * 1e-6);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  return 0;
}
