#include "vantage/robot_controller/robot_controller.hpp"

#include <sys/mman.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "vantage/common/file_io.hpp"
#include "vantage/controller/component_configs.hpp"
#include "vantage/controller/report.hpp"
#include "vantage/controller/robot_from_config.hpp"
#include "vantage/execution/execution.hpp"
#include "vantage/mapping/map_file.hpp"
#include "vantage/mapping/mapping_component.hpp"
#include "vantage/object_modeling/object_modeling_component.hpp"
#include "vantage/robot_io/viewer_messages.hpp"
#include "vantage/runtime/graph.hpp"
#include "vantage/runtime/stop_signal.hpp"
#include "vantage/runtime/threaded_executor.hpp"
#include "vantage/telemetry/telemetry_hub.hpp"
#include "vantage/view_selection/view_selection_component.hpp"

namespace vantage::robot_controller {

namespace {

using Clock = std::chrono::steady_clock;
using controller::RunConfig;
using view_selection::SnapshotPtr;

// Records a row per view-selection update, reports progress and stops the run at
// limits.max_iterations and max_wall_time_s. No ground truth: the controller has none.
class ControllerMonitor final : public runtime::Component {
 public:
  ControllerMonitor(const RunConfig& config, ControllerProgress progress, Clock::time_point start)
      : config_(config), progress_(std::move(progress)), start_(start) {}

  bool step(runtime::Context& context) override {
    bool work = false;
    if (auto v = map.read(); v.value != nullptr && v.is_new) {
      snapshot_ = *v.value;
      work = true;
    }
    if (auto v = robot_state.read(); v.value != nullptr && v.is_new) {
      distance_m_ = v.value->distance_traveled_m;
      work = true;
    }
    if (auto v = report.read(); v.value != nullptr && v.is_new) {
      const view_selection::ViewSelectionReport& r = *v.value;
      ControllerRow row;
      row.iteration = r.map_integrations;
      row.time_s = context.now_s();
      row.wall_s = std::chrono::duration<double>(Clock::now() - start_).count();
      row.frontier_triangles = r.frontier_triangles;
      row.surface_triangles = r.surface_triangles;
      row.distance_traveled_m = distance_m_;
      row.view_targets = r.stats.view_targets;
      row.update_time_s = r.duration_s;
      series_.push_back(row);
      if (progress_) progress_(row);
      work = true;
    }
    const std::uint64_t iterations = snapshot_ ? snapshot_->integration_count() : 0;
    if (config_.limits.max_iterations > 0 && iterations >= config_.limits.max_iterations) {
      limit_reason_ = "iteration limit";
      context.request_stop();
    }
    if (config_.limits.max_wall_time_s > 0 &&
        std::chrono::duration<double>(Clock::now() - start_).count() >=
            config_.limits.max_wall_time_s) {
      limit_reason_ = "wall-time limit";
      context.request_stop();
    }
    return work;
  }

  runtime::InputPort<SnapshotPtr>& map = add_latest_input<SnapshotPtr>("map");
  runtime::InputPort<execution::RobotState>& robot_state =
      add_latest_input<execution::RobotState>("robot");
  runtime::InputPort<view_selection::ViewSelectionReport>& report =
      add_latest_input<view_selection::ViewSelectionReport>("report");

  const SnapshotPtr& snapshot() const { return snapshot_; }
  const std::vector<ControllerRow>& series() const { return series_; }
  const std::string& limit_reason() const { return limit_reason_; }

 private:
  const RunConfig& config_;
  ControllerProgress progress_;
  Clock::time_point start_;
  SnapshotPtr snapshot_;
  double distance_m_ = 0.0;
  std::vector<ControllerRow> series_;
  std::string limit_reason_;
};

[[noreturn]] void fail(const RunConfig& config, const std::string& key, const std::string& what) {
  throw ConfigError(config.file.string() + ": " + key + ": expected " + what);
}

}  // namespace

ControllerOutcome run_controller(const RunConfig& config, std::ostream& log,
                                 const ControllerProgress& progress, const GraphExtension& extend) {
  const auto wall_start = Clock::now();
  if (!config.map_bounds_given) {
    fail(config, "map.bounds_min_m",
         "the mapped volume (map.bounds_min_m and map.bounds_max_m: vantage_controller has no "
         "scene)");
  }
  // A command is a step ahead of the robot, two when a tick comes late: the tolerance on where a
  // trajectory starts must leave room for that.
  if (!(config.robot_io.start_tolerance_me > config.timing.d_map_me)) {
    fail(config, "robot_io.start_tolerance_me",
         "more than timing.d_map_me (" + std::to_string(config.timing.d_map_me) +
             " me): a command runs a step ahead of the robot");
  }
  mapping::MapConfig map_config = config.map;
  map_config.validate();
  config.camera.validate();
  const Aabb bounds = map_config.bounds_m;

  // The robot model first (the link checks states against it), then the setup from the robot's
  // measured start.
  std::optional<robot::Configuration> provisional;
  if (config.robot != "arm") {
    robot::Configuration q(7);
    q << bounds.center_m(), 1.0, 0.0, 0.0, 0.0;
    provisional = q;
  }
  const controller::RobotSetup probe = controller::make_robot(config, bounds, provisional);
  robot_io::RobotLinkConfig lc;
  lc.io = config.robot_io;
  lc.camera = config.camera;
  lc.t_map_s = config.timing.t_map_s;
  if (probe.arm) {
    for (const robot::ChainJoint& j : probe.arm->chain().joints) lc.joint_names.push_back(j.name);
  }
  std::shared_ptr<runtime::ExternalClock> clock;
  if (config.robot_io.use_sim_time) clock = std::make_shared<runtime::ExternalClock>();
  auto link = std::make_shared<robot_io::RobotLink>(lc, probe.model, clock, log);
  const robot::Configuration start = link->wait_for_robot();
  const controller::RobotSetup setup = controller::make_robot(config, bounds, start);
  const robot::RobotModelPtr robot = setup.model;

  const view_selection::ViewSelectionComponentConfig vs =
      controller::make_view_selection_config(config);
  auto valuation = controller::make_valuation(config);

  mapping::MappingComponentConfig mc;
  mc.map = map_config;
  mc.initial_free = setup.initial_free;

  const controller::ObjectModelingSetup om = controller::make_object_modeling(config, map_config);
  const std::shared_ptr<const object_modeling::BackgroundModel>& background = om.background;
  const object_modeling::ObjectModelingComponentConfig& omc = om.config;

  // Each component's thread as realtime.threads has it (SCHED_FIFO, CPU, deadline).
  auto schedule = [&](const std::string& name, runtime::ScheduleConfig base = {}) {
    return config.realtime.schedule(name, base);
  };
  runtime::GraphBuilder b;
  b.add<robot_io::RobotInputComponent>("robot_input", schedule("robot_input"), link);
  auto& mapper = b.add<mapping::MappingComponent>("mapping", schedule("mapping"), mc);
  auto& vsel = b.add<view_selection::ViewSelectionComponent>(
      "view_selection", schedule("view_selection"), vs, robot, std::move(valuation), start);
  auto& exec = b.add<execution::ExecutionComponent>(
      "execution", schedule("execution", {.period_s = config.timing.t_map_s}),
      execution::ExecutionConfig{.d_map_me = config.timing.d_map_me,
                                 .command_lead_s = config.timing.t_map_s},
      robot, start);
  b.add<robot_io::RobotCommandComponent>("robot_command", schedule("robot_command"), link);
  auto& monitor =
      b.add<ControllerMonitor>("monitor", schedule("monitor"), config, progress, wall_start);
  if (background) {
    b.add<object_modeling::ObjectModelingComponent>("object_modeling", schedule("object_modeling"),
                                                    background, omc);
  }
  controller::connect_closed_loop(b, "robot_input.frames", config.timing.plan_queue_k,
                                  background != nullptr);
  b.connect("robot_input.override", "execution.override");
  b.connect("robot_input.state", "monitor.robot");
  b.connect("execution.state", "robot_input.command");
  b.connect("execution.state", "robot_command.command");
  b.connect("robot_input.state", "robot_command.robot");
  b.connect("mapping.snapshot", "monitor.map");
  b.connect("view_selection.report", "monitor.report");

  if (config.robot_io.viewer_rate_hz > 0.0) {
    b.add<robot_io::ViewerComponent>("viewer", schedule("viewer"), link);
    b.connect("mapping.snapshot", "viewer.map");
    b.connect("robot_input.state", "viewer.robot");
  }
  if (extend) extend(b);

  runtime::ThreadedExecutorConfig tc;
  tc.max_duration_s = config.limits.max_virtual_time_s;
  tc.clock = clock;
  runtime::ThreadedExecutor executor(b.build(), tc);
  if (config.realtime.lock_memory && ::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    log << "vantage_controller: warning: mlockall refused (" << std::strerror(errno)
        << "): memory stays pageable\n";
  }
  std::unique_ptr<telemetry::TelemetryHub> hub;
  if (config.telemetry.enabled) hub = std::make_unique<telemetry::TelemetryHub>(config.telemetry);
  link->start_time_origin();
  const runtime::RunResult result = executor.run();
  if (hub) {
    telemetry::Reporter timing = hub->make_reporter("controller");
    (void)telemetry::report_component_timing(timing, result.stats, result.elapsed_s);
    hub->flush();
  }

  ControllerOutcome out;
  out.run = result;
  out.runtime_s = result.elapsed_s;
  out.runtime_wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  // Every thread has joined: the mapper's map is safe to read.
  out.final_map = mapper.make_snapshot();
  out.iterations = out.final_map ? out.final_map->integration_count() : 0;
  out.distance_traveled_me = exec.follower().distance_traveled_me();
  const view_selection::ViewSelectionStats& st = vsel.selector().stats();
  out.view_targets = st.view_targets;
  out.planning_success_rate = st.planning_success_rate();
  out.avg_update_time_s = vsel.update_durations().mean_s();
  out.final_mesh = vsel.mesh();
  const std::size_t frontier = out.final_mesh.count(mapping::TriangleLabel::kFrontier);
  out.frontier_triangles_remaining = frontier;
  out.surface_triangles = out.final_mesh.size() - frontier;
  out.link = link->stats();
  out.distance_traveled_m = out.link.distance_traveled_m;
  out.series = monitor.series();
  if (result.status == runtime::RunStatus::kFailed) {
    out.terminated_because = "failed: " + result.error;  // before what the others saw meanwhile
  } else if (!vsel.terminated_because().empty()) {
    out.terminated_because = vsel.terminated_because();
  } else if (!monitor.limit_reason().empty()) {
    out.terminated_because = monitor.limit_reason();
  } else if (result.status == runtime::RunStatus::kDeadline) {
    out.terminated_because = "time limit";
  } else if (result.status == runtime::RunStatus::kInterrupted) {
    out.terminated_because = "interrupted";
  } else {
    out.terminated_because = runtime::to_string(result.status);
  }
  return out;
}

std::string controller_metrics_json(const RunConfig& config, const ControllerOutcome& o) {
  std::ostringstream j;
  j << std::setprecision(10);
  auto str = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') q += '\\';
      if (static_cast<unsigned char>(c) >= 0x20) q += c;
    }
    return q + "\"";
  };
  const robot_io::RobotLinkStats& l = o.link;
  j << "{\n"
    << "  \"config\": " << str(config.name) << ",\n"
    << "  \"robot\": " << str(config.robot) << ",\n"
    << "  \"valuation\": " << str(config.valuation) << ",\n"
    << "  \"executor\": \"threaded\",\n"
    << "  \"use_sim_time\": " << (config.robot_io.use_sim_time ? "true" : "false") << ",\n"
    << "  \"terminated_because\": " << str(o.terminated_because) << ",\n"
    << "  \"iterations\": " << o.iterations << ",\n"
    << "  \"runtime_s\": " << o.runtime_s << ",\n"
    << "  \"runtime_wall_s\": " << o.runtime_wall_s << ",\n"
    << "  \"distance_traveled_m\": " << o.distance_traveled_m << ",\n"
    << "  \"distance_traveled_me\": " << o.distance_traveled_me << ",\n"
    << "  \"view_targets\": " << o.view_targets << ",\n"
    << "  \"planning_success_rate\": " << o.planning_success_rate << ",\n"
    << "  \"avg_update_time_s\": " << o.avg_update_time_s << ",\n"
    << "  \"frontier_triangles_remaining\": " << o.frontier_triangles_remaining << ",\n"
    << "  \"surface_triangles\": " << o.surface_triangles << ",\n"
    << "  \"images_received\": " << l.images_received << ",\n"
    << "  \"frames_paired\": " << l.frames_paired << ",\n"
    << "  \"images_rejected\": " << l.images_rejected << ",\n"
    << "  \"images_out_of_order\": " << l.images_out_of_order << ",\n"
    << "  \"frames_unpaired\": " << l.frames_unpaired << ",\n"
    << "  \"states_received\": " << l.states_received << ",\n"
    << "  \"states_rejected\": " << l.states_rejected << ",\n"
    << "  \"clock_ticks\": " << l.clock_ticks << ",\n"
    << "  \"trajectories_sent\": " << l.trajectories_sent << ",\n"
    << "  \"holds\": " << l.holds << ",\n"
    << "  \"restarts\": " << l.restarts << ",\n"
    << "  \"held_s\": " << l.held_s << ",\n"
    << "  \"components\": [";
  for (std::size_t i = 0; i < o.run.stats.size(); ++i) {
    const runtime::ComponentStats& s = o.run.stats[i];
    j << (i ? ",\n" : "\n") << "    {\"name\": " << str(s.name) << ", \"steps\": " << s.steps
      << ", \"mean_step_s\": " << s.mean_step_s << ", \"p99_step_s\": " << s.p99_step_s
      << ", \"max_step_s\": " << s.max_step_s << ", \"overruns\": " << s.overruns
      << ", \"queue_drops\": " << s.queue_drops << "}";
  }
  j << "\n  ]\n}\n";
  return j.str();
}

void write_controller_results(const std::filesystem::path& dir, const RunConfig& config,
                              const ControllerOutcome& o) {
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / "metrics.json");  // it would vouch for the files replaced below
  std::ostringstream csv;
  csv << std::setprecision(10)
      << "iteration,time_s,wall_s,frontier_triangles,surface_triangles,distance_traveled_m,"
         "view_targets,update_time_s\n";
  for (const ControllerRow& r : o.series) {
    csv << r.iteration << ',' << r.time_s << ',' << r.wall_s << ',' << r.frontier_triangles << ','
        << r.surface_triangles << ',' << r.distance_traveled_m << ',' << r.view_targets << ','
        << r.update_time_s << '\n';
  }
  write_file_atomically(dir / "series.csv", csv.str());
  mapping::write_ply(dir / "final_map.ply", o.final_mesh);
  if (o.final_map) mapping::write_map_file(dir / mapping::kMapFileName, *o.final_map);
  // Last, the report and metrics.json, which vouches for them all (report.hpp).
  controller::write_report_then_metrics(dir, controller_metrics_json(config, o));
}

int controller_command(const ControllerCommandOptions& options, std::ostream& out,
                       std::ostream& err) {
  RunConfig config;
  try {
    config = controller::load_run_config(options.config, options.overrides);
  } catch (const std::exception& e) {
    err << "vantage_controller: " << e.what() << "\n";
    return 2;
  }
  std::filesystem::path dir = options.out_dir;
  if (dir.empty()) {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    std::ostringstream os;
    os << "results/" << config.name << "-controller-" << std::put_time(&tm, "%Y%m%d-%H%M%S");
    dir = os.str();
  }
  try {
    prepare_output_dir(dir);
  } catch (const std::exception& e) {
    err << "vantage_controller: " << e.what() << "\n";
    return 2;
  }
  ControllerProgress progress;
  if (!options.quiet) {
    progress = [&err](const ControllerRow& r) {
      err << "\r" << std::fixed << std::setprecision(1) << "iter " << r.iteration << "  t "
          << r.time_s << " s  frontier " << r.frontier_triangles << "  dist "
          << r.distance_traveled_m << " m  targets " << r.view_targets << "   " << std::flush;
    };
  }
  runtime::install_stop_signal_handlers();
  ControllerOutcome outcome;
  try {
    outcome = run_controller(config, err, progress);
  } catch (const ConfigError& e) {
    err << "vantage_controller: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "vantage_controller: " << config.file.string() << ": " << e.what() << "\n";
    return 2;
  }
  if (!options.quiet) err << "\n";
  try {
    write_controller_results(dir, config, outcome);
  } catch (const std::exception& e) {
    err << "vantage_controller: cannot write results: " << e.what() << "\n";
    return 1;
  }
  const robot_io::RobotLinkStats& l = outcome.link;
  out << std::fixed << std::setprecision(1) << "terminated: " << outcome.terminated_because
      << "\n  iterations " << outcome.iterations << ", time " << outcome.runtime_s << " s, wall "
      << outcome.runtime_wall_s << " s\n  frames " << l.frames_paired << " of " << l.images_received
      << " images (" << l.images_rejected << " rejected, " << l.images_out_of_order
      << " repeated or out of order, " << l.frames_unpaired << " without a state), holds "
      << l.holds << ", restarts " << l.restarts << "\n  distance " << outcome.distance_traveled_m
      << " m, view targets " << outcome.view_targets << ", frontier left "
      << outcome.frontier_triangles_remaining << "\n  results in " << dir.string() << "\n";
  if (outcome.run.status == runtime::RunStatus::kFailed) {
    err << "vantage_controller: " << outcome.run.error << "\n";
    return 1;
  }
  if (outcome.run.status == runtime::RunStatus::kInterrupted)
    return runtime::exit_code(outcome.run);
  return 0;
}

}  // namespace vantage::robot_controller
