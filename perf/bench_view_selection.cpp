// bench_view_selection: one view-selection update on a partially explored SIMENV1 map at 2 cm
// (640 x 480), its breakdown, and the interpolation planner side by side with OMPL's RRTConnect
// (Debian's libompl-dev) on the same start/goal pairs and the same collision checker.
//
// The snapshot: the real closed loop (config/simenv1_free_flyer.yaml: distance-to-cam, stepped
// executor) with modeled timing, so that it is the same map on every run, stopped after
// kIterations mapping iterations. That is the representative case: under 40 % of the surface
// observed and the map still full of frontier (a completed map has almost none, and an update on
// it is cheap). The start configuration is where the closed loop left the robot.
//
// The same fresh update on the arm's map (config/simenv1_arm.yaml after kIterations):
// update_arm_distance_to_cam_ms; on the apartment's (config/apartment_free_flyer.yaml after
// kApartmentIterations), with distance-to-cam and global-tour, and its ratio to SIMENV1's.
//
// COMBINED-CHDET-CAMDIST (paper §7.3, eq. 5) on SIMENV2 with object modeling: the closed loop of
// config/simenv0_free_flyer.yaml mapped to its end is the background (its map file), then
// config/simenv2_objects.yaml against it after kIterations - 1 and kIterations.
// update_combined_chdet_camdist_ms is a fresh selection with the objects part as the component
// runs it after a re-mesh: labeling the mesh's likely-changed triangles from the run's change grid
// and D_m by the heat method (ChangedDistanceField::update, its caches from the previous
// iteration's mesh), then ViewSelector::update with the valuation; _cold_ms with a new field
// (nothing cached), _same_mesh_ms on the same mesh again.
//
// Measured (wall clock, two TBB threads, medians; the machine is shared and noisy):
// - the update as ViewSelectionComponent::step does it: the labeled mesh (mesh_whole_map, the
//   reference mesher, as the paper's whole-map re-mesh; IncrementalMesher's first, full mesh of
//   the map one frame earlier (the same run one iteration shorter); and IncrementalMesher after
//   the last frame: the blocks that frame changed are re-meshed and stitched), the
//   ViewTargetIndex following that re-mesh, then ViewSelector::update on the
//   index's targets as a new selection (ViewSelector::reset before each, outside the timing: no
//   current target to continue, but the scratch buffers warm, as in a running loop), split into
//   UpdateTiming's parts; and the first update of a new selector, whose buffers are cold;
//   frontier extraction over the whole mesh (what the index replaces) for comparison;
// - planning from the start to kPairs viewing poses that pass the reachability and collision
//   filters: InterpolationPlanner::plan (checked all the way, no length limit) and RRTConnect
//   (SE3, the free-flyer's bounds, the same InterpolationPlanner::is_collision_free as state
//   validity, motions checked at the same steps of at most one voxel, kRrtTimeLimitS per solve,
//   time to the first solution, no simplification; kRrtRepeats solves per pair, seeded); and,
//   where the straight path is blocked, view selection's fallback, the lattice path planner.
// Ends with the `summary: <key> = <value>` lines.
#include <benchmark/benchmark.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/run_config.hpp"
#include "vantage/mapping/map_file.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/robot/free_flyer.hpp"
#include "vantage/runtime/timing.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/view_selection/changed_distance.hpp"
#include "vantage/view_selection/path_planner.hpp"
#include "vantage/view_selection/planner.hpp"
#include "vantage/view_selection/snapshot_queries.hpp"
#include "vantage/view_selection/valuation.hpp"
#include "vantage/view_selection/view_selection_component.hpp"
#include "vantage/view_selection/view_selector.hpp"

namespace {

using namespace vantage;
using perf::Clock;
using perf::median;
using perf::ms_since;
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace vs = view_selection;

constexpr std::uint64_t kIterations = 250;  // mapping iterations of the closed loop
constexpr int kPairs = 50;                  // start/goal pairs of the planner comparison
constexpr double kRrtTimeLimitS = 5.0;      // per RRTConnect solve
constexpr int kRrtRepeats = 3;              // RRTConnect solves per pair (random: a median)
constexpr int kInterpRepeats = 7;           // interpolation plans per pair (a median)
constexpr int kUpdateRepeats = 15;          // fresh updates behind the summary medians

// The closed loop's map after kIterations, and what view selection derives from it.
struct Fixture {
  controller::RunConfig config;
  controller::RunOutcome outcome;
  robot::RobotModelPtr model;                     // the run's robot
  std::shared_ptr<const robot::FreeFlyer> robot;  // the free-flyer's (planner comparison)
  std::unique_ptr<vs::SnapshotQueries> queries;
  mapping::LabeledMesh mesh;
  std::vector<vs::FrontierTriangle> frontier;
  std::unique_ptr<vs::ViewTargetIndex> view_targets;   // of `mesh`, as the component keeps them
  std::vector<mapping::BlockIndex> last_frame_blocks;  // blocks the last frame changed
  double d_planmax_me = 0.0;

  explicit Fixture(const char* config_file, std::vector<std::string> overrides = {},
                   std::uint64_t iterations = kIterations) {
    overrides.insert(overrides.end(), {"limits.max_iterations=" + std::to_string(iterations),
                                       "timing.mode=modeled", "telemetry.enabled=false"});
    config = controller::load_run_config(perf::source_file(config_file), overrides);
    const auto t0 = Clock::now();
    outcome = controller::run_closed_loop(config);
    const mapping::MapSnapshot& map = *outcome.final_map;
    std::printf(
        "snapshot: closed loop of %llu iterations (%.1f s wall), coverage %.3f, free-space "
        "completeness %.3f, %zu blocks\n",
        static_cast<unsigned long long>(map.integration_count()), ms_since(t0) * 1e-3,
        outcome.metrics.surface_coverage, outcome.metrics.free_space_completeness,
        map.block_count());
    model = controller::make_robot_model(config, sim::load_scene(config.scene));
    robot = std::dynamic_pointer_cast<const robot::FreeFlyer>(model);
    queries = std::make_unique<vs::SnapshotQueries>(outcome.final_map);
    mesh = mapping::mesh_whole_map(map);
    vs::extract_frontier_triangles(mesh, frontier);
    view_targets = std::make_unique<vs::ViewTargetIndex>(config.view_selection.target_min_spacing_m,
                                                         config.view_selection.target_min_area_m2);
    view_targets->rebuild(mesh);
    map.layer().for_each([&](const mapping::TsdfLayer::Entry& e) {
      if (e.modified_count == map.integration_count()) last_frame_blocks.push_back(e.index);
    });
    // As the component computes D_planmax under modeled timing (T_plan = the modeled duration).
    d_planmax_me =
        std::max(runtime::plan_length_limit(config.timing.modeled_update_s, config.timing.t_map_s,
                                            config.timing.d_map_me),
                 config.timing.d_map_me);
  }

  const mapping::MapSnapshot& map() const { return *outcome.final_map; }
  const robot::Configuration& start() const { return outcome.final_configuration; }

  std::unique_ptr<vs::ViewSelector> make_selector(const std::string& valuation = "") const {
    return std::make_unique<vs::ViewSelector>(
        config.view_selection, vs::ValuationRegistry::instance().create(
                                   valuation.empty() ? config.valuation : valuation,
                                   {config.seed, config.camera, config.valuation_options}));
  }

  // One update, as ViewSelectionComponent::step calls it (the robot not settled).
  vs::UpdateResult update(vs::ViewSelector& selector,
                          const vs::ObjectContext* objects = nullptr) const {
    return selector.update({*queries, frontier, *model, start(), d_planmax_me, false, &mesh,
                            &config.camera, objects, &view_targets->targets()});
  }
};

Fixture& fixture() {
  static Fixture f("config/simenv1_free_flyer.yaml");
  return f;
}
// The same run one mapping iteration earlier (the incremental re-mesh's starting point).
Fixture& fixture_before() {
  static Fixture f("config/simenv1_free_flyer.yaml", {}, kIterations - 1);
  return f;
}
// The same for the WAM (config/simenv1_arm.yaml: IK, arm collision, RRT-Connect fallback).
Fixture& arm_fixture() {
  static Fixture f("config/simenv1_arm.yaml");
  return f;
}
// The apartment (10 x 10 x 3 m, 40 x SIMENV1's volume) at 2 cm after kApartmentIterations: about
// a quarter of the surface observed, the frontier at its largest.
constexpr std::uint64_t kApartmentIterations = 1000;
Fixture& apartment_fixture() {
  static Fixture f("config/apartment_free_flyer.yaml", {}, kApartmentIterations);
  return f;
}
Fixture& apartment_fixture_before() {
  static Fixture f("config/apartment_free_flyer.yaml", {}, kApartmentIterations - 1);
  return f;
}

// SIMENV2 with object modeling after kIterations - 1 and kIterations (the same run: modeled
// timing is deterministic), against a completed SIMENV0 background.
struct ObjectsCase {
  std::unique_ptr<Fixture> before, now;
};
const ObjectsCase& objects_case() {
  static const ObjectsCase c = [] {
    const std::filesystem::path background =
        std::filesystem::temp_directory_path() /
        ("vantage_bench_background_" + std::to_string(::getpid()) + ".vmap");
    {
      // SIMENV0 mapped to the end, as the objects suite's background.
      const controller::RunOutcome simenv0 = controller::run_closed_loop(
          controller::load_run_config(perf::source_file("config/simenv0_free_flyer.yaml"),
                                      {"timing.mode=modeled", "telemetry.enabled=false"}));
      mapping::write_map_file(background, *simenv0.final_map);
    }
    const std::vector<std::string> with_background = {"object_modeling.background_map=" +
                                                      background.string()};
    ObjectsCase out;
    out.before =
        std::make_unique<Fixture>("config/simenv2_objects.yaml", with_background, kIterations - 1);
    out.now = std::make_unique<Fixture>("config/simenv2_objects.yaml", with_background);
    std::filesystem::remove(background);
    return out;
  }();
  return c;
}

struct CombinedUpdate {
  std::vector<double> after_frame_ms, cold_ms, warm_ms, objects_ms;
  std::int64_t likely_changed = 0, near_changed_frontier = 0;
};

// Fresh COMBINED-CHDET-CAMDIST selections with the objects part (see the file comment).
CombinedUpdate combined_updates(const ObjectsCase& c) {
  CombinedUpdate out;
  const Fixture& f = *c.now;
  if (!f.outcome.objects || !c.before->outcome.objects) return out;
  const auto selector = f.make_selector("combined-chdet-camdist");
  vs::ViewSelectionComponentConfig component;  // the component's geodesic range and threshold
  const double near_m = f.config.view_selection.near_changed_distance_m;
  auto make_field = [&] {
    return vs::ChangedDistanceField(component.geodesic, component.likely_changed_probability);
  };
  // One update on kIterations' map; returns (total, objects part) in ms.
  auto one = [&](vs::ChangedDistanceField& field) {
    selector->reset();
    const auto t0 = Clock::now();
    field.update(f.mesh, f.outcome.objects->grid, near_m);
    const double objects_ms = ms_since(t0);
    (void)f.update(*selector, &field.context());
    out.likely_changed = field.likely_changed_triangles();
    out.near_changed_frontier = field.near_changed_frontier();
    return std::pair(ms_since(t0), objects_ms);
  };
  {
    vs::ChangedDistanceField warmup = make_field();
    (void)one(warmup);  // the selector's scratch buffers
  }
  for (int i = 0; i < kUpdateRepeats; ++i) {
    // As the component runs it: the field last updated on the previous iteration's mesh.
    vs::ChangedDistanceField field = make_field();
    field.update(c.before->mesh, c.before->outcome.objects->grid, near_m);
    const auto [total_ms, objects_ms] = one(field);
    out.after_frame_ms.push_back(total_ms);
    out.objects_ms.push_back(objects_ms);
  }
  for (int i = 0; i < kUpdateRepeats; ++i) {
    vs::ChangedDistanceField field = make_field();
    out.cold_ms.push_back(one(field).first);
  }
  vs::ChangedDistanceField field = make_field();
  (void)one(field);
  for (int i = 0; i < kUpdateRepeats; ++i) out.warm_ms.push_back(one(field).first);
  return out;
}

// Median total (ms) of kUpdateRepeats fresh selections on a warm selector (the config's
// valuation unless one is named).
double median_fresh_update_ms(const Fixture& f, const std::string& valuation = "") {
  const auto selector = f.make_selector(valuation);
  (void)f.update(*selector);
  std::vector<double> total;
  for (int i = 0; i < kUpdateRepeats; ++i) {
    selector->reset();
    total.push_back(1e3 * f.update(*selector).timing.total_s);
  }
  return median(total);
}

// --- Mesh and update benchmarks

void BM_MeshWholeMap(benchmark::State& state) {
  const Fixture& f = fixture();
  std::size_t triangles = 0;
  for (auto _ : state) {
    const mapping::LabeledMesh m = mapping::mesh_whole_map(f.map());
    triangles = m.size();
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["frontier_triangles"] = static_cast<double>(f.frontier.size());
}
BENCHMARK(BM_MeshWholeMap)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

// A new IncrementalMesher (two threads): its first update meshes the whole map; the next
// re-meshes the pieces of the blocks that the last frame changed (the same pieces, hence the
// same work, as an update from the previous snapshot) and stitches them in.
// The component's re-mesh: IncrementalMesher's first, full mesh of the map one frame before `f`
// (`before`, the same deterministic run one iteration shorter), then the mesh after the last
// frame (the blocks it changed re-meshed), and the ViewTargetIndex following that change.
struct MeshTimes {
  double full_ms = 0.0, incremental_ms = 0.0, index_ms = 0.0;
  mapping::MeshUpdateStats stats;  // of the incremental update
  std::size_t written = 0;         // triangle slots it wrote
};
MeshTimes mesh_times(const Fixture& before, const Fixture& f) {
  mapping::IncrementalMesher mesher(2);
  vs::ViewTargetIndex index(f.config.view_selection.target_min_spacing_m,
                            f.config.view_selection.target_min_area_m2);
  MeshTimes t;
  auto t0 = Clock::now();
  index.rebuild(mesher.update(before.map()));
  t.full_ms = ms_since(t0);
  // The first update after a full mesh is far slower on a large mesh (300 ms on the apartment's
  // 1.5 M triangles, in the stitch): the last frame applied once untimed, undone (the same blocks
  // differ), then timed, as a running loop meets it.
  mesher.update(f.map(), f.last_frame_blocks);
  mesher.update(before.map(), f.last_frame_blocks);
  index.update(mesher.mesh(), mesher.last_change());
  t0 = Clock::now();
  mesher.update(f.map(), f.last_frame_blocks);
  t.incremental_ms = ms_since(t0);
  t.stats = mesher.last_stats();
  t.written = mesher.last_change().written.size();
  t0 = Clock::now();
  index.update(mesher.mesh(), mesher.last_change());
  t.index_ms = ms_since(t0);
  return t;
}

void BM_MeshIncrementalLastFrame(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    state.PauseTiming();
    mapping::IncrementalMesher mesher(2);
    mesher.update(fixture_before().map());
    state.ResumeTiming();
    mesher.update(f.map(), f.last_frame_blocks);
  }
  state.counters["changed_blocks"] = static_cast<double>(f.last_frame_blocks.size());
}
BENCHMARK(BM_MeshIncrementalLastFrame)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10)
    ->UseRealTime();

void BM_FrontierExtraction(benchmark::State& state) {
  const Fixture& f = fixture();
  std::vector<vs::FrontierTriangle> frontier;
  for (auto _ : state) {
    vs::extract_frontier_triangles(f.mesh, frontier);
    benchmark::DoNotOptimize(frontier.data());
  }
}
BENCHMARK(BM_FrontierExtraction)->Unit(benchmark::kMillisecond)->UseRealTime();

// ViewSelector::update with distance-to-cam, each a new selection: reset (outside the timing)
// after a first, untimed update that warms the scratch buffers. Counters: UpdateTiming's parts,
// ms per update.
void BM_UpdateDistanceToCam(benchmark::State& state) {
  const Fixture& f = fixture();
  vs::UpdateTiming sum;
  std::size_t targets = 0;
  vs::UpdateStatus status = vs::UpdateStatus::kNoFrontier;
  const auto selector = f.make_selector();
  (void)f.update(*selector);
  for (auto _ : state) {
    state.PauseTiming();
    selector->reset();
    state.ResumeTiming();
    const vs::UpdateResult r = f.update(*selector);
    const vs::UpdateTiming& t = r.timing;
    for (auto [acc, x] : {std::pair{&sum.targets_s, t.targets_s},
                          {&sum.suggestion_s, t.suggestion_s},
                          {&sum.valuation_s, t.valuation_s},
                          {&sum.reachability_s, t.reachability_s},
                          {&sum.collision_s, t.collision_s},
                          {&sum.visibility_s, t.visibility_s},
                          {&sum.measurability_s, t.measurability_s},
                          {&sum.planning_s, t.planning_s},
                          {&sum.total_s, t.total_s}}) {
      *acc += x;
    }
    targets = r.view_target_count;
    status = r.status;
  }
  auto avg_ms = [](double s) {
    return benchmark::Counter(1e3 * s, benchmark::Counter::kAvgIterations);
  };
  state.counters["targets_ms"] = avg_ms(sum.targets_s);
  state.counters["suggest_ms"] = avg_ms(sum.suggestion_s);
  state.counters["value_ms"] = avg_ms(sum.valuation_s);
  state.counters["reach_ms"] = avg_ms(sum.reachability_s);
  state.counters["collide_ms"] = avg_ms(sum.collision_s);
  state.counters["visible_ms"] = avg_ms(sum.visibility_s);
  state.counters["measure_ms"] = avg_ms(sum.measurability_s);
  state.counters["plan_ms"] = avg_ms(sum.planning_s);
  state.counters["view_targets"] = static_cast<double>(targets);
  state.SetLabel(std::string(vs::to_string(status)));
}
BENCHMARK(BM_UpdateDistanceToCam)->Unit(benchmark::kMillisecond)->Iterations(10)->UseRealTime();

// --- Planner comparison

struct PlannerPair {
  robot::Configuration goal;
  double distance_me = 0.0;
};

// Viewing poses of the update's targets that pass static reachability and collision (visibility
// and measurability are about the view, not the motion), spread over the targets: every k-th of
// them in target order (targets are sorted by spatial cell). Look-from-here poses are left out:
// they are rotations in place, not a planning problem.
std::vector<PlannerPair> planner_pairs(const Fixture& f) {
  const auto selector = f.make_selector();
  const std::vector<vs::ViewTarget> targets =
      vs::extract_view_targets(f.frontier, f.config.view_selection.target_min_spacing_m,
                               f.config.view_selection.target_min_area_m2);
  const Isometry3 T_W_C_start = f.robot->camera_pose(f.start());
  std::vector<vs::CandidatePose> candidates;
  for (std::uint32_t i = 0; i < targets.size(); ++i)
    selector->suggest_viewing_poses(targets[i], i, T_W_C_start, candidates);
  std::vector<PlannerPair> feasible;
  std::vector<robot::CollisionSphere> scratch;
  for (const vs::CandidatePose& c : candidates) {
    if (c.from_here) continue;
    const auto q = f.robot->configuration_for_camera_pose(c.T_W_C, f.start());
    if (!q || !vs::InterpolationPlanner::is_collision_free(*f.robot, *f.queries, *q, scratch))
      continue;
    feasible.push_back({*q, f.robot->distance(f.start(), *q)});
  }
  std::vector<PlannerPair> pairs;
  const std::size_t stride = std::max<std::size_t>(1, feasible.size() / kPairs);
  for (std::size_t i = 0; i < feasible.size() && pairs.size() < kPairs; i += stride)
    pairs.push_back(feasible[i]);
  std::printf("planner pairs: %zu of %zu feasible poses (%zu suggested for %zu targets)\n",
              pairs.size(), feasible.size(), candidates.size(), targets.size());
  return pairs;
}

const std::vector<PlannerPair>& pairs() {
  static const std::vector<PlannerPair> p = planner_pairs(fixture());
  return p;
}

// No length limit: the whole straight path, checked to the goal.
vs::PlanResult interp_plan(const Fixture& f, const PlannerPair& p,
                           const robot::Configuration& start) {
  return vs::InterpolationPlanner().plan(
      {start, p.goal, std::max(p.distance_me, f.queries->voxel_size_m()), true}, *f.robot,
      *f.queries);
}
vs::PlanResult interp_plan(const Fixture& f, const PlannerPair& p) {
  return interp_plan(f, p, f.start());
}

void BM_InterpolationPlanner(benchmark::State& state) {
  const Fixture& f = fixture();
  (void)pairs();  // collected before the timing
  int solved = 0;
  for (auto _ : state) {
    solved = 0;
    for (const PlannerPair& p : pairs())
      solved += interp_plan(f, p).status == vs::PlanStatus::kSuccess ? 1 : 0;
  }
  state.counters["pairs"] = static_cast<double>(pairs().size());
  state.counters["solved"] = solved;
  state.counters["s_per_pair"] =
      benchmark::Counter(static_cast<double>(pairs().size()) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_InterpolationPlanner)->Unit(benchmark::kMillisecond)->UseRealTime();

// The free-flyer's configuration [x, y, z, qw, qx, qy, qz] <-> an SE3 state.
robot::Configuration to_configuration(const ob::State* s) {
  const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
  const auto& r = se3->rotation();
  robot::Configuration q(7);
  q << se3->getX(), se3->getY(), se3->getZ(), r.w, r.x, r.y, r.z;
  return q;
}

void to_state(const robot::Configuration& q, ob::State* s) {
  auto* se3 = s->as<ob::SE3StateSpace::StateType>();
  se3->setXYZ(q[0], q[1], q[2]);
  auto& r = se3->rotation();
  r.w = q[3];
  r.x = q[4];
  r.y = q[5];
  r.z = q[6];
}

// The same validity test as the interpolation planner's steps: static reachability, then every
// collision sphere known free in the map.
class MapValidityChecker final : public ob::StateValidityChecker {
 public:
  MapValidityChecker(const ob::SpaceInformationPtr& si, const Fixture& f)
      : ob::StateValidityChecker(si), f_(f) {}
  bool isValid(const ob::State* s) const override {
    const robot::Configuration q = to_configuration(s);
    return f_.robot->within_bounds(q) &&
           vs::InterpolationPlanner::is_collision_free(*f_.robot, *f_.queries, q, scratch_);
  }

 private:
  const Fixture& f_;
  mutable std::vector<robot::CollisionSphere> scratch_;
};

// Checks a motion with InterpolationPlanner::check_motion, the check of our own straight plans:
// the free-flyer's interpolation at steps of at most one voxel of meter-equivalents, bounds then
// collision at each. (OMPL's DiscreteMotionValidator steps each subspace at a fraction of its own
// extent and cannot bound translation plus rotation per step as ours does.)
class InterpolationMotionValidator final : public ob::MotionValidator {
 public:
  InterpolationMotionValidator(const ob::SpaceInformationPtr& si, const Fixture& f)
      : ob::MotionValidator(si), f_(f) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    int checks = 0;
    const bool ok = vs::InterpolationPlanner::check_motion(
                        *f_.robot, *f_.queries, to_configuration(s1), to_configuration(s2), 1.0,
                        scratch_, checks) == vs::PlanStatus::kSuccess;
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  // Not used by RRTConnect; conservative: on failure the start is the last valid state.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

 private:
  const Fixture& f_;
  mutable std::vector<robot::CollisionSphere> scratch_;
};

struct PairResult {
  double interp_ms = 0.0, rrt_ms = 0.0;            // medians over the repeats
  bool interp_solved = false, rrt_solved = false;  // RRTConnect: every solve succeeded
  // View selection's fallback where the straight path is blocked (only tried there).
  double lattice_ms = 0.0;
  bool lattice_solved = false;
  double lattice_path_over_straight = 0.0;
  double rrt_path_over_straight = 0.0;  // RRTConnect's path length / the straight distance
  int rrt_segments = 0, rrt_segments_refuted = 0;  // re-planned by the interpolation planner
};

std::vector<PairResult> compare_planners(const Fixture& f) {
  // SE3 distance = translation + the SO3 arc length (half the rotation angle): the
  // meter-equivalents of our D_p (checked on the first pair below).
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  const double r = f.config.robot_radius_m;
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, f.outcome.bounds.min_m[i] + r);  // where the sphere's centre may be
    bounds.setHigh(i, f.outcome.bounds.max_m[i] - r);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  ss.setStateValidityChecker(std::make_shared<MapValidityChecker>(si, f));
  si->setMotionValidator(std::make_shared<InterpolationMotionValidator>(si, f));
  ss.setPlanner(std::make_shared<og::RRTConnect>(si));
  ss.setup();

  std::vector<PairResult> results;
  ob::ScopedState<ob::SE3StateSpace> start(space), goal(space);
  to_state(f.start(), start.get());
  bool checked_metric = false;
  for (const PlannerPair& p : pairs()) {
    PairResult res;
    std::vector<double> interp;
    for (int rep = 0; rep < kInterpRepeats; ++rep) {
      const auto t0 = Clock::now();
      res.interp_solved = interp_plan(f, p).status == vs::PlanStatus::kSuccess;
      interp.push_back(ms_since(t0));
    }
    res.interp_ms = median(interp);
    if (!res.interp_solved) {
      vs::LatticePathPlanner lattice(f.config.view_selection.path_planner);
      std::vector<double> ms;
      for (int rep = 0; rep < kInterpRepeats; ++rep) {
        lattice.forget_map();  // as at the start of each update: the node cache is cold
        const auto t0 = Clock::now();
        const vs::PathResult path = lattice.plan(f.start(), p.goal, *f.robot, *f.queries);
        ms.push_back(ms_since(t0));
        res.lattice_solved = path.status == vs::PathStatus::kFound;
        res.lattice_path_over_straight = path.length_me / p.distance_me;
      }
      res.lattice_ms = median(ms);
    }

    to_state(p.goal, goal.get());
    if (!checked_metric) {
      checked_metric = true;
      std::printf("metric, first pair: OMPL SE3 distance %.4f, ours %.4f me\n",
                  space->distance(start.get(), goal.get()), p.distance_me);
    }
    std::vector<double> rrt;
    res.rrt_solved = true;
    for (int rep = 0; rep < kRrtRepeats; ++rep) {
      ss.clear();
      ss.setStartAndGoalStates(start, goal);
      const auto t0 = Clock::now();
      const ob::PlannerStatus status = ss.solve(kRrtTimeLimitS);
      rrt.push_back(ms_since(t0));
      res.rrt_solved = res.rrt_solved && status == ob::PlannerStatus::EXACT_SOLUTION;
    }
    res.rrt_ms = median(rrt);
    if (res.rrt_solved) {  // the last solve's path
      const og::PathGeometric& path = ss.getSolutionPath();
      res.rrt_path_over_straight = path.length() / p.distance_me;
      // Every segment of the path must pass our own planner's check too.
      for (std::size_t i = 1; i < path.getStateCount(); ++i) {
        const robot::Configuration a = to_configuration(path.getState(i - 1));
        const robot::Configuration b = to_configuration(path.getState(i));
        ++res.rrt_segments;
        res.rrt_segments_refuted +=
            interp_plan(f, {b, f.robot->distance(a, b)}, a).status == vs::PlanStatus::kSuccess ? 0
                                                                                               : 1;
      }
    }
    results.push_back(res);
  }
  return results;
}

void print_summary() {
  const Fixture& f = fixture();
  // Update: new selections on a warm selector, and the first update of new selectors.
  std::vector<double> targets, suggestion, valuation, reach, collision, visibility, measure,
      planning, total, cold;
  vs::UpdateStatus status = vs::UpdateStatus::kNoFrontier;
  for (int i = 0; i < 5; ++i) cold.push_back(1e3 * f.update(*f.make_selector()).timing.total_s);
  const auto selector = f.make_selector();
  (void)f.update(*selector);
  for (int i = 0; i < kUpdateRepeats; ++i) {
    selector->reset();
    const vs::UpdateResult r = f.update(*selector);
    status = r.status;
    const vs::UpdateTiming& t = r.timing;
    targets.push_back(1e3 * t.targets_s);
    suggestion.push_back(1e3 * t.suggestion_s);
    valuation.push_back(1e3 * t.valuation_s);
    reach.push_back(1e3 * t.reachability_s);
    collision.push_back(1e3 * t.collision_s);
    visibility.push_back(1e3 * t.visibility_s);
    measure.push_back(1e3 * t.measurability_s);
    planning.push_back(1e3 * t.planning_s);
    total.push_back(1e3 * t.total_s);
  }
  // A whole update (fresh selection) with each of the paper's expensive valuations, on the same
  // snapshot; info-gain's rate is the candidates it rendered over its valuation time.
  struct ValuationUpdate {
    const char* name;
    const char* key;
    std::vector<double> total_ms, views_per_s;
  };
  std::vector<ValuationUpdate> expensive = {{"info-gain", "update_info_gain_ms", {}, {}},
                                            {"traversal-cost", "update_traversal_cost_ms", {}, {}},
                                            {"info-traversal", "update_info_traversal_ms", {}, {}}};
  for (ValuationUpdate& v : expensive) {
    const auto s = f.make_selector(v.name);
    (void)f.update(*s);
    for (int i = 0; i < 5; ++i) {
      s->reset();
      const vs::UpdateResult r = f.update(*s);
      v.total_ms.push_back(1e3 * r.timing.total_s);
      v.views_per_s.push_back(static_cast<double>(s->valuation().stats().last_candidates_scored) /
                              r.timing.valuation_s);
    }
  }
  // Meshes.
  std::vector<double> whole_ms, full_ms, incremental_ms, index_ms, frontier_ms;
  for (int i = 0; i < 5; ++i) {
    const auto t0 = Clock::now();
    const mapping::LabeledMesh m = mapping::mesh_whole_map(f.map());
    whole_ms.push_back(ms_since(t0));
  }
  for (int i = 0; i < 9; ++i) {
    const MeshTimes t = mesh_times(fixture_before(), f);
    full_ms.push_back(t.full_ms);
    incremental_ms.push_back(t.incremental_ms);
    index_ms.push_back(t.index_ms);
  }
  std::vector<vs::FrontierTriangle> frontier;  // reused, as the component's
  for (int i = 0; i < 21; ++i) {
    const auto t0 = Clock::now();
    vs::extract_frontier_triangles(f.mesh, frontier);
    frontier_ms.push_back(ms_since(t0));
  }
  // Planners.
  const std::vector<PairResult> results = compare_planners(f);
  std::vector<double> interp_all, interp_both, rrt_both, rrt_solved_ms, rrt_detour;
  std::vector<double> lattice_tried, lattice_both, rrt_lattice_both, lattice_detour;
  int interp_solved = 0, rrt_solved = 0, rrt_rescued = 0, segments = 0, refuted = 0;
  int lattice_solved = 0;
  for (const PairResult& r : results) {
    if (!r.interp_solved) {
      lattice_tried.push_back(r.lattice_ms);
      lattice_solved += r.lattice_solved;
      if (r.lattice_solved) lattice_detour.push_back(r.lattice_path_over_straight);
      if (r.lattice_solved && r.rrt_solved) {
        lattice_both.push_back(r.lattice_ms);
        rrt_lattice_both.push_back(r.rrt_ms);
      }
    }
    segments += r.rrt_segments;
    refuted += r.rrt_segments_refuted;
    interp_all.push_back(r.interp_ms);
    interp_solved += r.interp_solved;
    rrt_solved += r.rrt_solved;
    rrt_rescued += r.rrt_solved && !r.interp_solved;
    if (r.rrt_solved) {
      rrt_solved_ms.push_back(r.rrt_ms);
      rrt_detour.push_back(r.rrt_path_over_straight);
    }
    if (r.interp_solved && r.rrt_solved) {
      interp_both.push_back(r.interp_ms);
      rrt_both.push_back(r.rrt_ms);
    }
  }

  std::printf("\nupdate (fresh selection, distance-to-cam): %s, %zu view targets\n",
              std::string(vs::to_string(status)).c_str(),
              vs::extract_view_targets(f.frontier, f.config.view_selection.target_min_spacing_m,
                                       f.config.view_selection.target_min_area_m2)
                  .size());
  std::printf("mesh: %zu triangles, %zu frontier; last frame changed %zu blocks\n", f.mesh.size(),
              f.frontier.size(), f.last_frame_blocks.size());
  std::printf(
      "planners on %zu pairs: interpolation solved %d, RRTConnect solved %d (%d where "
      "interpolation failed), time limit %.0f s\n",
      results.size(), interp_solved, rrt_solved, rrt_rescued, kRrtTimeLimitS);
  std::printf("RRTConnect paths: %d segments, %d refuted by the interpolation planner's check\n",
              segments, refuted);
  std::printf("lattice path planner where interpolation failed: solved %d of %zu\n", lattice_solved,
              lattice_tried.size());
  std::printf("summary: update_distance_to_cam_ms = %.3f\n", median(total));
  {
    const Fixture& o = *objects_case().now;
    const CombinedUpdate c = combined_updates(objects_case());
    std::printf(
        "COMBINED on SIMENV2 (%zu triangles, %zu frontier): %zu objects, %lld likely-changed "
        "triangles, %lld frontier triangles near them\n",
        o.mesh.size(), o.frontier.size(),
        o.outcome.objects ? o.outcome.objects->objects.size() : std::size_t{0},
        static_cast<long long>(c.likely_changed), static_cast<long long>(c.near_changed_frontier));
    std::printf("summary: update_combined_chdet_camdist_ms = %.3f\n", median(c.after_frame_ms));
    std::printf("summary: update_combined_chdet_camdist_cold_ms = %.3f\n", median(c.cold_ms));
    std::printf("summary: update_combined_chdet_camdist_same_mesh_ms = %.3f\n", median(c.warm_ms));
    std::printf("summary: update_combined_objects_ms = %.3f\n", median(c.objects_ms));
  }
  std::printf("summary: update_arm_distance_to_cam_ms = %.3f\n",
              median_fresh_update_ms(arm_fixture()));
  {
    // The apartment against SIMENV1: the same update on a map 40 x larger.
    const Fixture& a = apartment_fixture();
    const double simenv1_ms = median_fresh_update_ms(f);
    const double apartment_ms = median_fresh_update_ms(a);
    std::printf("apartment after %llu iterations: coverage %.3f, %zu triangles, %zu frontier\n",
                static_cast<unsigned long long>(kApartmentIterations),
                a.outcome.metrics.surface_coverage, a.mesh.size(), a.frontier.size());
    std::printf("summary: update_apartment_distance_to_cam_ms = %.3f\n", apartment_ms);
    std::printf("summary: update_apartment_global_tour_ms = %.3f\n",
                median_fresh_update_ms(a, "global-tour"));
    std::printf("summary: update_global_tour_ms = %.3f\n",
                median_fresh_update_ms(f, "global-tour"));
    std::printf("summary: apartment_over_simenv1_update_ratio = %.2f\n", apartment_ms / simenv1_ms);
    // Its parts, and the re-mesh and view-target index after its last frame.
    std::vector<double> a_suggestion, a_valuation, a_rest, a_mesh, a_index;
    const auto s = a.make_selector();
    (void)a.update(*s);
    for (int i = 0; i < kUpdateRepeats; ++i) {
      s->reset();
      const vs::UpdateTiming t = a.update(*s).timing;
      a_suggestion.push_back(1e3 * t.suggestion_s);
      a_valuation.push_back(1e3 * t.valuation_s);
      a_rest.push_back(1e3 * (t.total_s - t.suggestion_s - t.valuation_s));
    }
    for (int i = 0; i < 5; ++i) {
      const MeshTimes t = mesh_times(apartment_fixture_before(), a);
      a_mesh.push_back(t.incremental_ms);
      a_index.push_back(t.index_ms);
      if (i == 0) {
        std::printf(
            "apartment's last-frame re-mesh: %zu pieces re-meshed, %zu of them unchanged, %zu "
            "triangles written; remesh %.1f ms, stitch %.1f ms\n",
            t.stats.remeshed_pieces, t.stats.unchanged_pieces, t.written, t.stats.remesh_ms,
            t.stats.stitch_ms);
      }
    }
    std::printf("apartment: %zu view targets, last frame changed %zu blocks\n",
                a.view_targets->targets().size(), a.last_frame_blocks.size());
    std::printf("summary: update_apartment_suggestion_ms = %.3f\n", median(a_suggestion));
    std::printf("summary: update_apartment_valuation_ms = %.3f\n", median(a_valuation));
    std::printf("summary: update_apartment_filters_and_planning_ms = %.3f\n", median(a_rest));
    std::printf("summary: update_apartment_mesh_incremental_ms = %.3f\n", median(a_mesh));
    std::printf("summary: update_apartment_view_target_index_ms = %.3f\n", median(a_index));
  }
  for (ValuationUpdate& v : expensive)
    std::printf("summary: %s = %.3f\n", v.key, median(v.total_ms));
  std::printf("summary: info_gain_views_per_s = %.0f\n", median(expensive[0].views_per_s));
  std::printf("summary: update_targets_ms = %.3f\n", median(targets));
  std::printf("summary: update_suggestion_ms = %.3f\n", median(suggestion));
  std::printf("summary: update_valuation_ms = %.3f\n", median(valuation));
  std::printf("summary: update_reachability_ms = %.3f\n", median(reach));
  std::printf("summary: update_collision_ms = %.3f\n", median(collision));
  std::printf("summary: update_visibility_ms = %.3f\n", median(visibility));
  std::printf("summary: update_measurability_ms = %.3f\n", median(measure));
  std::printf("summary: update_planning_ms = %.3f\n", median(planning));
  std::printf("summary: update_cold_selector_ms = %.3f\n", median(cold));
  std::printf("summary: update_mesh_whole_map_ms = %.3f\n", median(whole_ms));
  std::printf("summary: update_mesh_full_ms = %.3f\n", median(full_ms));
  std::printf("summary: update_mesh_incremental_ms = %.3f\n", median(incremental_ms));
  std::printf("summary: update_view_target_index_ms = %.3f\n", median(index_ms));
  std::printf("summary: update_frontier_extraction_ms = %.3f\n", median(frontier_ms));
  // interp_plan_ms: every pair (a failed plan stops at the first blocked step, as in view
  // selection). The ratio counts only the pairs that both planners solved: a failure is not a
  // time to compare (the interpolation gives up at the first collision, RRTConnect at its time
  // limit).
  std::printf("summary: interp_plan_ms = %.4f\n", median(interp_all));
  std::printf("summary: interp_plan_solved_ms = %.4f\n", median(interp_both));
  std::printf("summary: rrtconnect_plan_ms = %.3f\n", median(rrt_solved_ms));
  std::printf("summary: rrtconnect_path_over_straight_ratio = %.2f\n", median(rrt_detour));
  std::printf("summary: planner_pairs = %zu\n", results.size());
  std::printf("summary: interp_solved_pairs = %d\n", interp_solved);
  std::printf("summary: rrtconnect_solved_pairs = %d\n", rrt_solved);
  std::printf("summary: rrtconnect_over_interp_ratio = %.1f\n",
              interp_both.empty() ? 0.0 : median(rrt_both) / median(interp_both));
  // The lattice path planner (view selection's fallback) on the pairs where the straight path is
  // blocked; its ratio over the pairs of those that both it and RRTConnect solved.
  std::printf("summary: lattice_plan_ms = %.3f\n", median(lattice_tried));
  std::printf("summary: lattice_solved_pairs = %d\n", lattice_solved);
  std::printf("summary: lattice_path_over_straight_ratio = %.2f\n", median(lattice_detour));
  std::printf("summary: rrtconnect_over_lattice_ratio = %.2f\n",
              lattice_both.empty() ? 0.0 : median(rrt_lattice_both) / median(lattice_both));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(1);  // before any planner exists: the same RRTConnect runs every time
  (void)fixture();        // the closed loops run before the benchmark table
  (void)arm_fixture();
  (void)apartment_fixture();
  (void)fixture_before();
  (void)apartment_fixture_before();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  return 0;
}
