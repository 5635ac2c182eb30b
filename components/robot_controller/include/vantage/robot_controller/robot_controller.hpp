// vantage_controller: the embedded robot controller (issue 15, docs/robot_io.md). It runs
// mapping, object modeling (when configured), view selection and execution under the
// ThreadedExecutor, and reaches the robot only through DDS (robot_io::RobotLink): depth images
// and robot states in, trajectories out. The same run config as `vantage run` minus the scene:
// the map's bounds come from map.bounds_min_m / bounds_max_m, the robot's start from its first
// measured state, and time from the clock topic (robot_io.use_sim_time) or the system clock.
// It links no sim/ code: it is what ships on the robot.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "vantage/controller/component_configs.hpp"
#include "vantage/controller/run_config.hpp"
#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/robot_io/robot_link.hpp"
#include "vantage/runtime/graph.hpp"
#include "vantage/runtime/run_result.hpp"

namespace vantage::robot_controller {

// One row per view-selection update (results' series.csv).
struct ControllerRow {
  std::uint64_t iteration = 0;  // map integrations
  double time_s = 0.0;          // executor time (sim time with use_sim_time)
  double wall_s = 0.0;
  std::size_t frontier_triangles = 0;
  std::size_t surface_triangles = 0;
  double distance_traveled_m = 0.0;  // measured camera body path
  std::uint64_t view_targets = 0;
  double update_time_s = 0.0;
};

struct ControllerOutcome {
  runtime::RunResult run;
  std::string terminated_because;
  std::uint64_t iterations = 0;
  double runtime_s = 0.0;  // executor seconds
  double runtime_wall_s = 0.0;
  double distance_traveled_m = 0.0;   // measured (robot states)
  double distance_traveled_me = 0.0;  // commanded (execution)
  std::uint64_t view_targets = 0;
  double planning_success_rate = 0.0;
  double avg_update_time_s = 0.0;
  std::size_t frontier_triangles_remaining = 0;
  std::size_t surface_triangles = 0;
  robot_io::RobotLinkStats link;
  std::vector<ControllerRow> series;
  mapping::LabeledMesh final_mesh;
  // The mapper's map when the run ended, every frame it integrated included: present even when
  // a fault ends the run before the monitor saw a snapshot.
  std::shared_ptr<const mapping::MapSnapshot> final_map;
};

// Runs until view selection ends the run, a limit, SIGINT/SIGTERM or a failure; holds the robot
// at the end. Progress rows go to `progress` when set (on the monitor's thread); events (holds,
// dropped data) are logged on `log`. Throws ConfigError or std::runtime_error (one line) for a
// config it cannot run or a robot that does not answer within robot_io.connect_timeout_s.
// `extend` may add components and connections to the graph before it is built (a benchmark's
// probes; the controller's components are named as in docs/robot_io.md).
using ControllerProgress = std::function<void(const ControllerRow&)>;
using controller::GraphExtension;
ControllerOutcome run_controller(const controller::RunConfig& config, std::ostream& log,
                                 const ControllerProgress& progress = {},
                                 const GraphExtension& extend = {});

// metrics.json of a controller run.
std::string controller_metrics_json(const controller::RunConfig& config,
                                    const ControllerOutcome& outcome);
// Writes metrics.json (last), series.csv, final_map.ply and map.vmap under dir, each atomically.
void write_controller_results(const std::filesystem::path& dir, const controller::RunConfig& config,
                              const ControllerOutcome& outcome);

struct ControllerCommandOptions {
  std::filesystem::path config;
  std::vector<std::string> overrides;
  std::filesystem::path out_dir;  // empty: results/<config>-controller-<time>
  bool quiet = false;
};
// `vantage_controller CONFIG [--set key=value]... [--out DIR] [--quiet]`. Returns the exit code:
// 0 done, 1 failed, 2 bad config, 128 + signal when interrupted (results written first).
int controller_command(const ControllerCommandOptions& options, std::ostream& out,
                       std::ostream& err);

}  // namespace vantage::robot_controller
