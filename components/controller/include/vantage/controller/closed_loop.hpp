// The closed loop of `vantage run`: sim camera -> mapping -> view selection -> execution -> sim
// camera, wired as one runtime graph that runs under the SteppedExecutor (experiments, tests:
// virtual time, deterministic with modeled timing) or the ThreadedExecutor (real time).
//
//   execution (periodic, T_map) --state--> camera (renders at the new pose) --frames-->
//   mapping (lasts T_map) --map--> view selection --plans (k)--> execution
//                                  monitor (ground-truth figures, progress, limits)
//
// Thread safety: a ClosedLoop is built and run by one thread; the progress callback is called
// from the monitor component's thread.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vantage/controller/component_configs.hpp"
#include "vantage/controller/run_config.hpp"
#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/object_modeling/object_modeling_component.hpp"
#include "vantage/robot/robot_model.hpp"
#include "vantage/runtime/run_result.hpp"
#include "vantage/sim/ground_truth.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::controller {

// One row of series.csv: the figures after a view-selection update (ground-truth figures are
// refreshed every output.metrics_every_iterations mapping iterations).
struct SeriesRow {
  std::uint64_t iteration = 0;  // mapping iterations (frames integrated)
  double virtual_time_s = 0.0;
  double wall_time_s = 0.0;
  double surface_coverage = 0.0;
  double free_space_completeness = 0.0;
  std::size_t frontier_triangles = 0;
  double distance_traveled_m = 0.0;
  double distance_traveled_me = 0.0;
  std::uint64_t view_targets = 0;
  double planning_success_rate = 1.0;
  double update_time_s = 0.0;
  std::uint64_t updates = 0;
  Vec3 camera_position_m = Vec3::Zero();
  Quat camera_orientation = Quat::Identity();  // body frame, world
  // Object modeling runs (-1 otherwise): likely-changed triangles of the update's mesh, and the
  // paper's §7.3 score, frontier triangles within 3 cm (geodesic) of them.
  std::int64_t likely_changed_triangles = -1;
  std::int64_t near_changed_frontier = -1;
};

// One row of view_targets.csv: a view target as the monitor saw it selected (the latest report
// of each update: under the threaded executor a target replaced within one update is missed).
struct ViewTargetRow {
  std::uint64_t iteration = 0;  // mapping iterations when it was selected
  double virtual_time_s = 0.0;
  std::uint64_t view_targets = 0;           // targets selected so far, this one included
  Vec3 target_W = Vec3::Zero();             // the frontier point to observe, world frame (m)
  Isometry3 T_W_C = Isometry3::Identity();  // the camera's optical pose at the chosen view
};

// metrics.json.
struct Metrics {
  std::string config;
  std::string scene;
  std::string valuation;
  std::string executor;
  std::uint64_t seed = 0;
  std::uint64_t iterations = 0;
  double runtime_virtual_s = 0.0;
  double runtime_wall_s = 0.0;
  double distance_traveled_m = 0.0;
  double distance_traveled_me = 0.0;
  std::uint64_t view_targets = 0;
  std::uint64_t updates = 0;
  std::uint64_t plans_tried = 0;
  std::uint64_t plans_succeeded = 0;
  std::uint64_t plans_via_path = 0;   // of plans_succeeded: around obstacles (lattice path)
  std::uint64_t paths_gave_up = 0;    // failed plans whose lattice search ran out of budget
  std::uint64_t paths_not_found = 0;  // failed plans with no lattice path
  double planning_success_rate = 1.0;
  double avg_update_time_s = 0.0;
  double p99_update_time_s = 0.0;
  // The process's peak resident memory at the end of the run (MiB; getrusage ru_maxrss), and the
  // wall time the monitor spent evaluating the ground-truth figures (s) and its share of
  // runtime_wall_s: the cost of measuring the run, not of running it.
  double peak_rss_mib = 0.0;
  double ground_truth_eval_wall_s = 0.0;
  double ground_truth_eval_fraction = 0.0;
  double surface_coverage = 0.0;
  double free_space_completeness = 0.0;
  std::uint64_t frontier_triangles_remaining = 0;
  std::uint64_t surface_triangles = 0;
  std::string terminated_because;
  // Surface coverage of each scene object (room parts included), in scene order: where the
  // unobserved rest of the surface is.
  std::vector<std::pair<std::string, double>> coverage_by_object;
  std::uint64_t rejected_reachability = 0, rejected_collision = 0, rejected_visibility = 0,
                rejected_measurability = 0;
  std::uint64_t targets_seen = 0, targets_unmeasurable = 0;
  std::uint64_t look_from_here_fallbacks = 0;  // selections redone with rotations in place
  std::uint64_t returns_to_start = 0;          // view_selection.return_to_start_when_stuck motions
  std::uint64_t targets_in_queued_view = 0;    // skipped: the queued motion will see them
  std::uint64_t view_targets_after_bounds_frontier = 0;  // after the bounds' frontier was added
  // The valuation's work: evaluate() calls, candidate poses given and scored (e.g. rendered by
  // info-gain: the others failed reachability or collision).
  std::uint64_t valuation_evaluations = 0, valuation_candidates = 0,
                valuation_candidates_scored = 0;
  std::string robot;  // the model's name (free_flyer, the URDF robot name)
  // Arm runs: the arm-observable samples over all observable ones (the coverage denominator is
  // the former); the realized camera's largest position error against the commanded one (m);
  // frames in which a link touched a scene solid; robot pixels the self-filter dropped.
  double robot_observable_fraction = 1.0;
  double max_camera_tracking_error_m = 0.0;
  std::uint64_t collisions = 0;
  std::uint64_t self_filtered_pixels = 0;
  // Object modeling runs (object_modeling.background_map): objects found and removed regions at
  // the end; the component's mean cost per frame (wall, ms).
  bool object_modeling = false;
  std::uint64_t objects_found = 0;
  std::uint64_t removed_regions = 0;
  std::uint64_t likely_changed_triangles = 0;
  double change_detection_ms = 0.0;
  double change_fusion_ms = 0.0;
  double segmentation_ms = 0.0;
  // The §7.3 score over the run (series.csv's near_changed_frontier): its value when something
  // first was likely changed, its peak, its value at the end, and the last iteration (and
  // virtual time) at which it was above that end value; -1 without object modeling or before
  // anything changed.
  std::int64_t near_changed_frontier_start = -1;
  std::int64_t near_changed_frontier_end = -1;
  std::int64_t near_changed_frontier_peak = -1;
  std::int64_t near_changed_frontier_last_iteration = -1;
  double near_changed_frontier_last_time_s = -1.0;
  double objects_update_ms = 0.0;  // view selection's labeling + geodesics per update (mean)
  // Against the scene's moved solids (controller/object_evaluation.hpp; the worst group's).
  std::uint64_t object_groups_expected = 0;
  std::uint64_t object_groups_found_once = 0;
  std::uint64_t objects_spurious = 0;
  double object_precision = 0.0;
  double object_recall = 0.0;
  double object_model_coverage = 0.0;
};

struct RunOutcome {
  runtime::RunResult run;
  Metrics metrics;
  std::vector<SeriesRow> series;
  std::vector<ViewTargetRow> view_target_rows;
  // The run config that produced it, as loaded (--set values applied): config.yaml.
  std::string config_yaml;
  mapping::LabeledMesh final_mesh;
  // The map the run ended with (the monitor's last snapshot; null if no frame was integrated)
  // and the robot's configuration then: where benchmarks and tests pick up a run.
  std::shared_ptr<const mapping::MapSnapshot> final_map;
  robot::Configuration final_configuration;
  Aabb bounds;  // the scene's mapped volume
  // The observable ground-truth samples the final map has not observed (what surface coverage
  // misses; unobserved.ply): where to look when a run ends short of full coverage.
  std::vector<sim::SurfaceSample> unobserved_samples;
  // Runs with object modeling: what it knew at the end (null otherwise), the map mesh it
  // segmented with each triangle's object (index into objects->objects, -1: background), and
  // the background map's surface seen to be gone, with the background mesh it lies on.
  object_modeling::ObjectSnapshotPtr objects;
  mapping::LabeledMesh objects_map_mesh;
  std::vector<std::int32_t> triangle_object;
  std::vector<object_modeling::MeshRegion> removed_regions;
  mapping::LabeledMesh removed_mesh;  // the removed regions' triangles of the background mesh
};

using ProgressCallback = std::function<void(const SeriesRow&)>;

// Loads the scene, builds the camera, the ground truth and the graph, runs to termination.
// Throws ConfigError / std::runtime_error for bad input (before anything runs). `extend` may add
// components and connections before the graph is built.
RunOutcome run_closed_loop(const RunConfig& config, const ProgressCallback& progress = {},
                           const GraphExtension& extend = {});

// The run's robot model as run_closed_loop builds it: the free-flyer inside the scene's bounds,
// or the URDF arm with the run's arm.* settings (IK avoiding self-collision). Throws ConfigError
// or robot::RobotDescriptionError for bad input. For benchmarks and tools that pick up a run.
robot::RobotModelPtr make_robot_model(const RunConfig& config, const sim::Scene& scene);

// The checks run_closed_loop makes on its input before it builds anything, given the run's scene
// (sim::load_scene(config.scene)): the map config inside the scene's bounds and the camera are
// valid, and the robot can be built (an arm's URDF and start configuration). For validating many
// runs before the first one starts. Throws std::invalid_argument ("MapConfig: ...",
// "camera.<key>: expected ..."), ConfigError or robot::RobotDescriptionError.
void check_run_config(const RunConfig& config, const sim::Scene& scene);

// A map made elsewhere (vantage_controller's map.vmap) measured against the config's scene with
// the ground truth a `vantage run` of that config uses (an arm's: what it can observe).
struct MapEvaluation {
  std::uint64_t iterations = 0;
  double surface_coverage = 0.0;
  double free_space_completeness = 0.0;
};
// Throws ConfigError / std::runtime_error (one line) for a bad config, or a map whose voxel
// size or bounds differ from the run's.
MapEvaluation evaluate_map(const RunConfig& config, const mapping::MapSnapshot& map,
                           const std::filesystem::path& map_file);
// `vantage evaluate CONFIG MAP.vmap`: prints the evaluation as one JSON object. Exit 0, or 2
// with a one-line error.
int evaluate_command(const std::string& config_file, const std::vector<std::string>& overrides,
                     const std::string& map_file, std::ostream& out, std::ostream& err);

}  // namespace vantage::controller
