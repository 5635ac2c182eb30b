// The configuration of one closed-loop run (`vantage run CONFIG.yaml`): every key, its unit,
// default and range is listed in docs/config.md. Plain structs with in-class defaults; one
// loader that validates every key and rejects unknown ones.
// Thread safety: plain values.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/mapping/map_config.hpp"
#include "vantage/object_modeling/object_modeling_component.hpp"
#include "vantage/robot_io/robot_io_config.hpp"
#include "vantage/runtime/graph.hpp"
#include "vantage/sim/arm_plant.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/telemetry/telemetry_config.hpp"
#include "vantage/view_selection/view_selector.hpp"

namespace vantage::controller {

enum class ExecutorKind { kStepped, kThreaded };
enum class TimingMode { kMeasured, kModeled };

struct TimingConfig {
  double t_map_s = 0.2;          // T_map: duration of one mapping iteration (virtual, stepped)
  double t_plan_prior_s = 0.05;  // T_plan prior until updates are measured
  double d_map_me = 0.02;        // D_map: camera motion per mapping iteration, meter-equiv.
  int plan_queue_k = 2;          // k: plans pending at most (paper §5)
  TimingMode mode = TimingMode::kMeasured;  // view-selection update durations
  double modeled_update_s = 0.02;           // duration of an update when mode = modeled
  double ewma_alpha = 0.2;                  // weight of a new measurement in the T_plan estimate
};

struct LimitsConfig {
  std::uint64_t max_iterations = 0;  // mapping iterations; 0 = none
  double max_virtual_time_s = 0.0;   // 0 = none
  double max_wall_time_s = 0.0;      // 0 = none
};

struct OutputConfig {
  int metrics_every_iterations = 5;        // ground-truth coverage is evaluated this often
  double ground_truth_free_voxel_m = 0.0;  // 0: the map's voxel size
};

// robot: arm. The arm's URDF, where its base stands, where it starts, and the parts of the loop
// that only an arm has (docs/config.md).
struct ArmRunConfig {
  std::filesystem::path description;   // robot_description: URDF, relative to the config file
  std::string camera_link = "camera";  // robot_camera_link
  Isometry3 T_W_base = Isometry3::Identity();  // robot_base_pose
  std::vector<double> start_configuration;     // robot_start_configuration: joint positions
  double sphere_padding_m = 0.01;       // arm.sphere_padding_m: collision spheres grow by this
  double initial_free_margin_m = 0.15;  // arm.initial_free_margin_m: carve around the arm
  double self_filter_margin_m = 0.03;   // arm.self_filter_margin_m: robot pixels dropped
  int ik_restarts = 30;                 // arm.ik_restarts: IK attempts after the seeded one
  bool ik_keeps_seed_roll = true;       // arm.ik_keeps_seed_roll: no needless camera roll
  bool dynamics = true;       // arm.dynamics: Simbody plant; false: the camera is where commanded
  sim::ArmPlantConfig plant;  // arm.plant.*
  // arm.observable_*: the arm-observable ground truth (poses of random collision-free
  // configurations until a batch adds less than observable_min_gain of the samples).
  int observable_batch = 400;
  double observable_min_gain = 0.005;
  int observable_max_configurations = 20000;
};

// object_modeling.*: change detection against a background map and object segmentation (paper
// §7.3); on when background_map is given. The detector's depth noise model is the camera's.
struct ObjectModelingRunConfig {
  std::filesystem::path background_map;  // a map.vmap of an earlier run (relative to the file)
  object_modeling::ObjectModelingComponentConfig component;
  // View selection's geodesic D_m is computed this far from the likely-changed surface (m).
  double geodesic_max_distance_m = 0.25;
  bool enabled() const { return !background_map.empty(); }
};

// realtime.*: the threads of the ThreadedExecutor's components (vantage_controller, and
// `vantage run` with executor: threaded) and memory locking (vantage_controller).
struct ThreadSettings {
  int fifo_priority = 0;         // SCHED_FIFO priority 1..99; 0: the default scheduler
  int cpu = -1;                  // the CPU the thread is pinned to; -1: any
  double deadline_s = 0.0;       // steps longer than this (s) count as deadline misses; 0: none
  double stall_timeout_s = 0.0;  // a step running longer (s) fails the run; 0: never
  std::uint32_t max_consecutive_overruns = 0;  // periodic: this many in a row fail it; 0: never
};
struct RealtimeConfig {
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE) before the run starts
  std::map<std::string, ThreadSettings> threads;  // by component name
  // `base` with the settings given for `component`.
  runtime::ScheduleConfig schedule(const std::string& component,
                                   runtime::ScheduleConfig base) const;
};
// The component names realtime.threads may name.
const std::vector<std::string>& realtime_component_names();

struct RunConfig {
  std::filesystem::path file;  // the config file it came from
  std::string name;            // file stem, e.g. simenv1_free_flyer
  // The YAML it was read from, --set values applied, under a comment naming the file and the
  // values (config.yaml in the results).
  std::string effective_yaml;
  std::filesystem::path scene;       // resolved relative to the config file; empty: none given
  std::string robot = "free_flyer";  // free_flyer | arm
  double robot_radius_m = 0.1;       // free-flyer collision sphere
  ArmRunConfig arm;                  // robot: arm
  std::string valuation = "distance-to-cam";
  view_selection::ValuationOptions valuation_options;  // parameters of the built-in valuations
  ExecutorKind executor = ExecutorKind::kStepped;
  std::uint64_t seed = 1;
  double initial_free_cube_m = 0.4;  // side of the cube carved around the start pose
  mapping::MapConfig map;            // bounds come from the scene (vantage run, sim_robot)
  bool map_bounds_given = false;  // map.bounds_min_m and bounds_max_m were set (the controller's)
  CameraIntrinsics camera;
  sim::NoiseConfig noise;
  view_selection::ViewSelectionConfig view_selection;
  ObjectModelingRunConfig object_modeling;
  TimingConfig timing;
  LimitsConfig limits;
  OutputConfig output;
  // telemetry.*: Cyclone DDS topics (docs/telemetry.md); off unless the config turns it on.
  telemetry::TelemetryConfig telemetry{.enabled = false};
  // robot_io.*: the DDS topics of vantage_controller and `vantage sim_robot` (docs/robot_io.md).
  robot_io::RobotIoConfig robot_io;
  RealtimeConfig realtime;

  // The scene file; throws ConfigError "<file>: scene: expected a scene file" when none was
  // given (vantage run and sim_robot need one; vantage_controller reads none).
  const std::filesystem::path& require_scene() const;
};

// Loads a run config, applying `overrides` ("key=value", like --set) first. Throws ConfigError
// with a one-line message naming the file, the line (or --set) and the key.
RunConfig load_run_config(const std::filesystem::path& file,
                          const std::vector<std::string>& overrides = {});

}  // namespace vantage::controller
