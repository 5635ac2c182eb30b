// Reduced closed loops (5 cm voxels, 160 x 120 camera) through the same code as `vantage run`.
#include "vantage/controller/closed_loop.hpp"

#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <limits>
#include <thread>

#include "sanitizers.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/controller/results.hpp"
#include "vantage/mapping/completeness.hpp"
#include "vantage/robot/serial_arm.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::controller {
namespace {

const std::filesystem::path kReduced = "tests/controller/data/reduced_simenv1.yaml";

// Stepped runs are deterministic; threaded runs follow the machine's real-time scheduling (a 30 ms
// T_map overruns on a loaded 2-core machine), so their coverage varies by a few percent
// (0.947 was seen in a CI-like run while another build shared the cores). At 5 cm voxels the
// 10 cm band of a 4 cm table top seen from above closes its underside without frontier, and
// coverage counts only measured surfaces, so the undersides count only where some view from
// below happened to measure them (random-frontier: 0.949 with the shipped selection defaults).
constexpr double kSteppedMinCoverage = 0.94;
constexpr double kThreadedMinCoverage = 0.92;

void expect_completed(const RunOutcome& o, double min_coverage = kSteppedMinCoverage) {
  EXPECT_TRUE(o.run.ok()) << o.run.error;
  // Ended by one of the map-completion conditions (paper §7), not by a limit.
  EXPECT_TRUE(o.metrics.terminated_because == "no frontier left" ||
              o.metrics.terminated_because == "no frontier that can be planned to")
      << o.metrics.terminated_because;
  EXPECT_GE(o.metrics.surface_coverage, min_coverage);
  EXPECT_GE(o.metrics.free_space_completeness, 0.9);
  EXPECT_GT(o.metrics.distance_traveled_m, 0.5);
  EXPECT_GT(o.metrics.view_targets, 0u);
  EXPECT_FALSE(o.series.empty());
  // The final map and configuration are handed back (benchmarks pick up a run from them).
  ASSERT_NE(o.final_map, nullptr);
  EXPECT_EQ(o.final_map->integration_count(), o.metrics.iterations);
  EXPECT_EQ(o.final_configuration.size(), 7);
}

TEST(ClosedLoopTest, DistanceToCamCompletesSimenv1Stepped) {
  const RunOutcome o = run_closed_loop(load_run_config(kReduced));
  expect_completed(o);
  // The results are written and complete.
  const auto dir = std::filesystem::temp_directory_path() / "vantage_closed_loop_test";
  write_results(dir, o);
  for (const char* f : {"metrics.json", "series.csv", "final_map.ply", "unobserved.ply",
                        "render.png", "completeness.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  std::filesystem::remove_all(dir);
}

TEST(ClosedLoopTest, RandomFrontierCompletesSimenv1Stepped) {
  expect_completed(run_closed_loop(load_run_config(kReduced, {"valuation=random-frontier"})));
}

TEST(ClosedLoopTest, DistanceToCamCompletesSimenv1Threaded) {
  // Real time: T_map of 30 ms keeps the run short; plans still move D_map per iteration.
  expect_completed(
      run_closed_loop(load_run_config(
          kReduced, {"executor=threaded", "timing.t_map_s=0.03", "limits.max_virtual_time_s=300"})),
      kThreadedMinCoverage);
}

TEST(ClosedLoopTest, RandomFrontierCompletesSimenv1Threaded) {
  expect_completed(run_closed_loop(load_run_config(
                       kReduced, {"executor=threaded", "valuation=random-frontier",
                                  "timing.t_map_s=0.03", "limits.max_virtual_time_s=300"})),
                   kThreadedMinCoverage);
}

// The apartment (10 x 10 x 3 m, four rooms) at 5 cm with global-tour, to the end. Its 10 cm
// interior walls are two voxels thick at 5 cm: the truncation bands of their two sides meet, so
// parts of them never hold a measured zero crossing and coverage ends between 0.87 and 0.92
// (stepped; which parts happen to be measured follows the route), not at the 2 cm run's 0.998.
const std::filesystem::path kReducedApartment = "tests/controller/data/reduced_apartment.yaml";
constexpr double kApartmentMinCoverage = 0.86;
constexpr double kApartmentThreadedMinCoverage = 0.8;  // 0.865 seen alone; CI shares the cores

TEST(ClosedLoopTest, GlobalTourCompletesApartmentStepped) {
  const RunOutcome o = run_closed_loop(load_run_config(kReducedApartment));
  expect_completed(o, kApartmentMinCoverage);
  EXPECT_GE(o.metrics.free_space_completeness, 0.98);
  EXPECT_GT(o.metrics.distance_traveled_m, 50.0);  // through every room
}

TEST(ClosedLoopTest, GlobalTourCompletesApartmentThreaded) {
  expect_completed(run_closed_loop(load_run_config(kReducedApartment,
                                                   {"executor=threaded", "timing.t_map_s=0.03",
                                                    "limits.max_virtual_time_s=600"})),
                   kApartmentThreadedMinCoverage);
}

// Injected faults under the threaded executor: a component that throws, mapping's own step
// running past its stall_timeout_s (set by config), a component that overruns every period. Each
// ends the run as failed with the component named in metrics.json, and the results are written.
TEST(ClosedLoopTest, InjectedFaultsEndTheRunNamingTheComponent) {
  struct Thrower final : runtime::Component {
    bool step(runtime::Context& ctx) override {
      if (ctx.step_index() == 5) throw std::runtime_error("injected fault");
      return true;
    }
  };
  struct Overrunner final : runtime::Component {
    bool step(runtime::Context&) override {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      return true;
    }
  };
  const std::vector<std::string> threaded = {"executor=threaded", "timing.t_map_s=0.03",
                                             "limits.max_virtual_time_s=60"};
  std::vector<std::string> stalling = threaded;
  stalling.push_back("realtime.threads.mapping.stall_timeout_s=0.0001");
  struct Case {
    const char* name;
    std::vector<std::string> overrides;
    GraphExtension extend;
    std::string reason;
  };
  const Case cases[] = {
      {"throws", threaded,
       [](runtime::GraphBuilder& b) { b.add<Thrower>("fault", {.period_s = 0.02}); },
       "component 'fault' failed in step(): injected fault"},
      {"stalls", stalling, {}, "component 'mapping' failed in step(): stalled: its step has run"},
      {"overruns", threaded,
       [](runtime::GraphBuilder& b) {
         b.add<Overrunner>("fault", {.period_s = 0.01, .max_consecutive_overruns = 3});
       },
       "component 'fault' failed in step(): overran its period of 0.01 s 3 times in a row"},
  };
  for (const Case& c : cases) {
    const RunOutcome o = run_closed_loop(load_run_config(kReduced, c.overrides), {}, c.extend);
    EXPECT_EQ(o.run.status, runtime::RunStatus::kFailed) << c.name;
    EXPECT_EQ(o.metrics.terminated_because.rfind("failed: " + c.reason, 0), 0u)
        << c.name << ": " << o.metrics.terminated_because;
    const auto dir = std::filesystem::temp_directory_path() /
                     ("vantage_fault_" + std::string(c.name) + "_" + std::to_string(::getpid()));
    write_results(dir, o);
    EXPECT_NE(read_file(dir / "metrics.json").find(c.reason), std::string::npos) << c.name;
    for (const char* f : {"series.csv", "final_map.ply", "render.png", "completeness.svg"})
      EXPECT_TRUE(std::filesystem::exists(dir / f)) << c.name << ": " << f;
    std::filesystem::remove_all(dir);
  }
}

TEST(ClosedLoopTest, SameSeedAndModeledTimingGiveIdenticalMetrics) {
  const RunConfig c = load_run_config(kReduced, {"limits.max_iterations=150"});
  RunOutcome a = run_closed_loop(c);
  RunOutcome b = run_closed_loop(c);
  clear_machine_figures(a.metrics);
  clear_machine_figures(b.metrics);
  EXPECT_EQ(metrics_json(a.metrics), metrics_json(b.metrics));
  ASSERT_EQ(a.series.size(), b.series.size());
  for (auto& r : a.series) r.wall_time_s = 0;
  for (auto& r : b.series) r.wall_time_s = 0;
  EXPECT_EQ(series_csv(a.series), series_csv(b.series));
  EXPECT_EQ(a.metrics.terminated_because, "iteration limit");
}

// What coverage misses is handed back and written: every sample in unobserved.ply is one the
// final map has not observed.
TEST(ClosedLoopTest, UnobservedSamplesAreWhatCoverageMisses) {
  const RunOutcome o = run_closed_loop(load_run_config(kReduced, {"limits.max_iterations=60"}));
  ASSERT_NE(o.final_map, nullptr);
  ASSERT_FALSE(o.unobserved_samples.empty());
  const auto observed = mapping::make_observed_predicate(*o.final_map);
  std::size_t room_or_object = 0;
  for (const sim::SurfaceSample& s : o.unobserved_samples) {
    EXPECT_FALSE(observed(s.point_W, s.normal_W));
    room_or_object += s.object >= 0;
  }
  EXPECT_EQ(room_or_object, o.unobserved_samples.size());
  EXPECT_LT(o.metrics.surface_coverage, 1.0);

  const std::string ply = unobserved_ply(o.unobserved_samples);
  const std::string count_line =
      "element vertex " + std::to_string(o.unobserved_samples.size()) + "\n";
  EXPECT_NE(ply.find(count_line), std::string::npos);
  const std::size_t body = ply.find("end_header\n") + 11;
  EXPECT_EQ(ply.size() - body, o.unobserved_samples.size() * (6 * sizeof(float) + 4));
}

// The walls of SIMENV1 lie on the map's bounds. Carving the whole room free at the start leaves
// no unseen voxel inside the bounds: the only frontier is on the bounds' faces, which the mesher
// adds only when the run would otherwise end. Without it the run ends at once, unmapped.
TEST(ClosedLoopTest, FrontierOnTheBoundsIsViewedBeforeTheRunEnds) {
  const std::vector<std::string> carved_room = {"initial_free_cube_m=6",
                                                "limits.max_iterations=40"};
  std::vector<std::string> off = carved_room;
  off.push_back("view_selection.frontier_on_bounds_before_ending=false");
  const RunOutcome without = run_closed_loop(load_run_config(kReduced, off));
  ASSERT_TRUE(without.run.ok()) << without.run.error;
  EXPECT_EQ(without.metrics.terminated_because, "no frontier left");
  EXPECT_EQ(without.metrics.view_targets, 0u);
  const RunOutcome with = run_closed_loop(load_run_config(kReduced, carved_room));
  ASSERT_TRUE(with.run.ok()) << with.run.error;
  EXPECT_EQ(with.metrics.terminated_because, "iteration limit");
  EXPECT_GT(with.metrics.view_targets, 0u);
  EXPECT_EQ(with.metrics.view_targets_after_bounds_frontier, with.metrics.view_targets);
  EXPECT_GT(with.metrics.distance_traveled_m, 0.3);  // toward the walls
  EXPECT_EQ(without.metrics.distance_traveled_m, 0.0);
}

TEST(ClosedLoopTest, SurfaceWithoutDepthEndsByMeasurabilityInsteadOfLooping) {
  const RunOutcome o = run_closed_loop(
      load_run_config(kReduced, {"scene=no_return.yaml", "limits.max_virtual_time_s=3000"}));
  EXPECT_TRUE(o.run.ok()) << o.run.error;
  EXPECT_NE(o.metrics.terminated_because, "virtual-time limit");
  EXPECT_GT(o.metrics.rejected_measurability + o.metrics.targets_unmeasurable, 0u);
}

// The WAM on its pedestal (tests/controller/data/reduced_simenv1_arm.yaml): Simbody moves the arm,
// the camera renders from the plant's state with the arm in view, coverage counts what the arm can
// observe.
const std::filesystem::path kReducedArm = "tests/controller/data/reduced_simenv1_arm.yaml";

void expect_arm_completed(const RunOutcome& o, double min_coverage) {
  expect_completed(o, min_coverage);
  EXPECT_EQ(o.metrics.robot, "wam7");
  EXPECT_GT(o.metrics.robot_observable_fraction, 0.5);
  EXPECT_LT(o.metrics.robot_observable_fraction, 1.0);
  EXPECT_EQ(o.metrics.collisions, 0u);
  EXPECT_LT(o.metrics.max_camera_tracking_error_m, 1e-3);
  EXPECT_GT(o.metrics.max_camera_tracking_error_m, 0.0);  // the plant, not the command
  EXPECT_GT(o.metrics.self_filtered_pixels, 0u);          // the camera saw the arm
}

TEST(ClosedLoopTest, ArmCompletesSimenv1Stepped) {
  const RunConfig c = load_run_config(kReducedArm);
  const RunOutcome o = run_closed_loop(c);
  expect_arm_completed(o, 0.95);
  // The self-filter keeps the arm out of the map: no surface where the arm ends.
  robot::SerialArmConfig ac;
  ac.T_W_base = c.arm.T_W_base;
  ac.sphere_padding_m = 0.0;
  const auto arm = robot::SerialArm::from_urdf(c.arm.description, "camera", ac);
  std::vector<robot::CollisionSphere> spheres;
  arm->collision_spheres(o.final_configuration, spheres);
  const mapping::LabeledMesh& mesh = o.final_mesh;
  std::size_t inside = 0;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    if (mesh.info[t].label != mapping::TriangleLabel::kSurface) continue;
    const Vec3 centroid = mesh.info[t].centroid_m.cast<double>();
    for (std::size_t s = arm->fixed_sphere_count(); s < spheres.size(); ++s) {
      inside += (centroid - spheres[s].center_W).norm() < spheres[s].radius_m - 0.05;
    }
  }
  EXPECT_EQ(inside, 0u);
}

// Real time with T_map of 30 ms keeps the run short, but 5 cm per 30 ms is faster than the WAM's
// joints follow (the plant lags by centimetres): here the camera is where execution commands it.
// The plant's tracking is checked by the stepped run above.
// A sanitized build, about 8 times slower, cannot complete this run in real time (under ASan it
// reached a coverage of 0.38 in the 400 s): there it runs 300 iterations at 8 times T_map, which
// exercise the same threaded code paths for ASan and UBSan, and checks the run, not completion.
TEST(ClosedLoopTest, ArmCompletesSimenv1Threaded) {
  const RunOutcome o = run_closed_loop(load_run_config(
      kReducedArm,
      {"executor=threaded", "arm.dynamics=false",
       "timing.t_map_s=" + std::to_string(0.03 * vantage::testing::kSanitizerSlowdown),
       VANTAGE_SANITIZED ? "limits.max_iterations=300" : "limits.max_virtual_time_s=400"}));
  if (VANTAGE_SANITIZED) {
    EXPECT_TRUE(o.run.ok()) << o.run.error;
    EXPECT_EQ(o.metrics.terminated_because, "iteration limit");
    EXPECT_GT(o.metrics.distance_traveled_m, 0.1);
  } else {
    expect_completed(o, 0.9);
    EXPECT_GT(o.metrics.self_filtered_pixels, 0u);  // a whole run looks at the arm somewhere
  }
  EXPECT_EQ(o.metrics.collisions, 0u);
  EXPECT_EQ(o.metrics.max_camera_tracking_error_m, 0.0);
}

TEST(ClosedLoopTest, ArmReplayWithModeledTimingIsBitIdentical) {
  const RunConfig c = load_run_config(kReducedArm, {"limits.max_iterations=150"});
  RunOutcome a = run_closed_loop(c);
  RunOutcome b = run_closed_loop(c);
  EXPECT_GT(a.metrics.view_targets, 0u);
  clear_machine_figures(a.metrics);
  clear_machine_figures(b.metrics);
  EXPECT_EQ(metrics_json(a.metrics), metrics_json(b.metrics));
  for (auto& r : a.series) r.wall_time_s = 0;
  for (auto& r : b.series) r.wall_time_s = 0;
  EXPECT_EQ(series_csv(a.series), series_csv(b.series));
  EXPECT_EQ(a.final_configuration, b.final_configuration);
}

// Object modeling (paper §7.3) in the reduced loop: a reduced SIMENV0 run's map.vmap is the
// background of reduced SIMENV2 runs with change detection on. SIMENV2's moved solids form two
// groups (the beam on its two pillars, and the ball): each must be found once.
const std::filesystem::path kReducedEnv0 = "tests/controller/data/reduced_simenv0.yaml";
const std::filesystem::path kReducedObjects = "tests/controller/data/reduced_simenv2_objects.yaml";
const Vec3 kArchCentroid(0.35, 0.30, 0.85);  // the beam and pillars' surface, give or take
const Vec3 kBallCentroid(-0.50, -0.25, 0.71);

class ObjectLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: CTest runs each test in its own process, several at once.
    dir_ = std::filesystem::temp_directory_path() /
           ("vantage_object_loop_test_" + std::to_string(::getpid()));
    const RunOutcome background = run_closed_loop(load_run_config(kReducedEnv0));
    ASSERT_TRUE(background.run.ok()) << background.run.error;
    write_results(dir_ / "background", background);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static std::vector<std::string> with_background(std::vector<std::string> overrides) {
    overrides.push_back("object_modeling.background_map=" +
                        (dir_ / "background" / "map.vmap").string());
    return overrides;
  }
  // Each of SIMENV2's groups found exactly once (an object whose centroid lies within 6 cm of
  // the group's). Anything else fails, unless `tolerate_static_specks`: then an object of less
  // than 0.02 m^2 within 8 cm (two voxels) of a solid that did not move may pass (see the
  // threaded test).
  static void expect_groups_found(const RunOutcome& o, bool tolerate_static_specks = false) {
    ASSERT_NE(o.objects, nullptr);
    const sim::Scene scene = sim::load_scene("config/scenes/simenv2.yaml");
    auto static_distance_m = [&](const Vec3& p) {
      double d = std::numeric_limits<double>::infinity();
      for (const sim::SceneObject& solid : scene.objects) {
        if (solid.moved || solid.is_room()) continue;
        const Vec3 outside = (solid.bounds_W.min_m - p).cwiseMax(p - solid.bounds_W.max_m);
        d = std::min(d, outside.cwiseMax(0.0).norm());
      }
      return d;
    };
    int arch = 0, ball = 0, other = 0, specks = 0;
    for (const object_modeling::ObjectModel& object : o.objects->objects) {
      const Vec3& c = object.region.centroid_m;
      if ((c - kArchCentroid).norm() < 0.06) {
        ++arch;
      } else if ((c - kBallCentroid).norm() < 0.06) {
        ++ball;
      } else if (tolerate_static_specks && object.region.area_m2 < 0.02 &&
                 static_distance_m(c) < 0.08) {
        ++specks;
        std::cout << "a speck beside static geometry at " << c.transpose() << ", "
                  << object.region.area_m2 << " m^2\n";
      } else {
        ++other;
        ADD_FAILURE() << "spurious object at " << c.transpose() << ", " << object.region.area_m2
                      << " m^2, " << static_distance_m(c) << " m from static solids";
      }
    }
    EXPECT_EQ(arch, 1);
    EXPECT_EQ(ball, 1);
    EXPECT_EQ(o.metrics.objects_found, 2u + specks);
    EXPECT_EQ(other, 0);
  }
  static std::filesystem::path dir_;
};
std::filesystem::path ObjectLoopTest::dir_;

TEST_F(ObjectLoopTest, FindsSimenv2sGroupsStepped) {
  const RunOutcome o = run_closed_loop(load_run_config(kReducedObjects, with_background({})));
  EXPECT_TRUE(o.run.ok()) << o.run.error;
  expect_groups_found(o);
  // Each group's own model (integrated from its pixels) against its ground-truth surface.
  EXPECT_GE(o.metrics.object_precision, 0.95);
  EXPECT_GE(o.metrics.object_recall, 0.95);
  EXPECT_GE(o.metrics.object_model_coverage, 0.95);
  EXPECT_TRUE(o.metrics.object_modeling);
  // The §7.3 score was recorded along the run and is zero at the end of a completed map.
  EXPECT_GT(o.metrics.near_changed_frontier_peak, 0);
  EXPECT_GT(o.metrics.near_changed_frontier_last_iteration, 0);
  ASSERT_FALSE(o.series.empty());
  EXPECT_EQ(o.series.back().near_changed_frontier, 0);
  const auto out = dir_ / "simenv2";
  write_results(out, o);
  for (const char* f : {"objects.json", "background.ply", "removed.ply", "map.vmap"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  for (const object_modeling::ObjectModel& object : o.objects->objects)
    EXPECT_TRUE(std::filesystem::exists(out / "objects" /
                                        ("object_" + std::to_string(object.id) + ".ply")));
}

// In real time the views differ from run to run. At the reduced 4 cm voxels a 4 cm table leg or
// a table's edge sits at the grid's limit: both maps place it up to a voxel off, differently per
// view, and in about one run in four a few triangles beside one read as new (0.005-0.016 m^2,
// 2-7 cm from a leg or edge in the runs seen). The full-scale suite at 2 cm finds none
// (docs/results.md). So here such specks pass; the groups, and nothing in free space, are exact.
// A sanitized build stretches T_map and the time limit by its slowdown, so that mapping and
// object modeling keep the release build's pace relative to each other.
TEST_F(ObjectLoopTest, FindsSimenv2sGroupsThreaded) {
  const double slowdown = vantage::testing::kSanitizerSlowdown;
  const RunOutcome o = run_closed_loop(load_run_config(
      kReducedObjects,
      with_background({"executor=threaded", "timing.t_map_s=" + std::to_string(0.03 * slowdown),
                       "limits.max_virtual_time_s=" + std::to_string(300 * slowdown)})));
  EXPECT_TRUE(o.run.ok()) << o.run.error;
  expect_groups_found(o, /*tolerate_static_specks=*/true);
}

// COMBINED-CHDET-CAMDIST finishes the frontier next to what changed first, and with
// stop_when_objects_complete the run ends there.
TEST_F(ObjectLoopTest, CombinedFinishesTheObjectsBeforeDistanceToCam) {
  const RunOutcome dtc = run_closed_loop(load_run_config(kReducedObjects, with_background({})));
  const RunOutcome combined = run_closed_loop(
      load_run_config(kReducedObjects, with_background({"valuation=combined-chdet-camdist"})));
  ASSERT_TRUE(combined.run.ok()) << combined.run.error;
  expect_groups_found(combined);
  EXPECT_LT(combined.metrics.near_changed_frontier_last_iteration,
            dtc.metrics.near_changed_frontier_last_iteration);
  const RunOutcome stopped = run_closed_loop(load_run_config(
      kReducedObjects, with_background({"valuation=combined-chdet-camdist",
                                        "view_selection.stop_when_objects_complete=true"})));
  EXPECT_EQ(stopped.metrics.terminated_because, "objects complete");
  EXPECT_LT(stopped.metrics.iterations, combined.metrics.iterations);
  EXPECT_LE(stopped.metrics.near_changed_frontier_last_iteration,
            static_cast<std::int64_t>(stopped.metrics.iterations));
}

// Short threaded runs of every component the closed loop has: the free-flyer loop, then object
// modeling with change detection against a short stepped SIMENV0 run's map. CI runs this test in
// the ThreadSanitizer build (make tsan), where a step takes about ten times as long: T_map is 0.1 s
// and the runs end by their iteration limit, so the test checks that they ran and ended cleanly
// and leaves coverage to the tests above.
TEST(ClosedLoopTest, ShortThreadedRunsOfEveryComponent) {
  // TBB's tasks run on the thread that asks for them: Debian's TBB is not built for TSan, which
  // would see every parallel_for's hand-over and join as a race (and spend minutes matching them
  // against suppressions). The components' own threads, queues and snapshots are what is tested.
  const tbb::global_control serial_tbb(tbb::global_control::max_allowed_parallelism, 1);
  const std::vector<std::string> threaded = {"executor=threaded", "timing.t_map_s=0.1",
                                             "limits.max_iterations=30",
                                             "limits.max_virtual_time_s=120"};
  const RunOutcome flyer = run_closed_loop(load_run_config(kReduced, threaded));
  ASSERT_TRUE(flyer.run.ok()) << flyer.run.error;
  EXPECT_EQ(flyer.metrics.terminated_because, "iteration limit");
  EXPECT_GE(flyer.metrics.iterations, 30u);
  EXPECT_GT(flyer.metrics.distance_traveled_m, 0.0);

  const auto dir = std::filesystem::temp_directory_path() /
                   ("vantage_threaded_runs_" + std::to_string(::getpid()));
  const RunOutcome background =
      run_closed_loop(load_run_config(kReducedEnv0, {"limits.max_iterations=30"}));
  ASSERT_TRUE(background.run.ok()) << background.run.error;
  write_results(dir, background);
  std::vector<std::string> objects = threaded;
  objects.push_back("object_modeling.background_map=" + (dir / "map.vmap").string());
  objects.push_back("valuation=combined-chdet-camdist");
  const RunOutcome o = run_closed_loop(load_run_config(kReducedObjects, objects));
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(o.run.ok()) << o.run.error;
  EXPECT_EQ(o.metrics.terminated_because, "iteration limit");
  EXPECT_GE(o.metrics.iterations, 30u);
  ASSERT_NE(o.objects, nullptr);
  EXPECT_TRUE(o.metrics.object_modeling);
}

TEST_F(ObjectLoopTest, ABackgroundMapOfAnotherGridIsAOneLineError) {
  try {
    run_closed_loop(load_run_config(kReducedObjects, with_background({"map.voxel_size_m=0.05"})));
    FAIL() << "a 4 cm background passed for a 5 cm run";
  } catch (const std::exception& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("map.vmap: voxel size 0.04 m does not match the run's map (0.05 m)"),
              std::string::npos)
        << message;
  }
  try {
    run_closed_loop(
        load_run_config(kReducedObjects, {"object_modeling.background_map=/nope.vmap"}));
    FAIL() << "a missing background map passed";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nope.vmap: cannot read"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vantage::controller
