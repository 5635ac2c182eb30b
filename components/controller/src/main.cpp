// The `vantage` binary: the embedded robot controller's entry point.
//   vantage run CONFIG.yaml [--set key=value]... [--out DIR] [--quiet | --jsonl]
//   vantage experiment SUITE.yaml [--out DIR] [--jobs N]
//   vantage evaluate CONFIG.yaml MAP.vmap [--set key=value]...
//   vantage report DIR
//   vantage render --scene FILE --pose x,y,z,roll,pitch,yaw --out DIR
//   vantage scene generate --rooms N --seed S --out FILE
//   vantage oracle CONFIG.yaml [--set key=value]... [--out DIR]
//   vantage telemetry [--topic T]... [--format text|jsonl] [--count N] [--timeout S]
//   vantage sim_robot CONFIG.yaml [--set key=value]... [--speed X] [--duration S]
//                     [--start-time S] [--start Q,...]
//   vantage security init DIR [--config CONFIG.yaml]
#include <CLI/CLI.hpp>

#include <iostream>

#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/experiment_command.hpp"
#include "vantage/controller/oracle.hpp"
#include "vantage/controller/report.hpp"
#include "vantage/controller/run_command.hpp"
#include "vantage/sim/render_tool.hpp"
#include "vantage/sim/scene_generator.hpp"
#ifdef VANTAGE_WITH_DDS
#include "vantage/controller/run_config.hpp"
#include "vantage/controller/sim_robot.hpp"
#include "vantage/robot_io/dds_security.hpp"
#include "vantage/telemetry/telemetry_command.hpp"
#endif

int main(int argc, char** argv) {
  CLI::App app{"Vantage: active mapping and active object segmentation"};
  app.require_subcommand(1);

  vantage::controller::RunCommandOptions run;
  bool quiet = false, jsonl = false;
  std::string out_dir;
  auto* run_cmd = app.add_subcommand("run", "run a closed loop to completion");
  run_cmd->add_option("config", run.config, "run configuration (YAML)")->required();
  run_cmd->add_option("--set", run.overrides, "override a config key: key=value (repeatable)");
  run_cmd->add_option("--out", out_dir, "results directory (default results/<config>-<time>)");
  auto* q = run_cmd->add_flag("--quiet", quiet, "print nothing while running");
  run_cmd->add_flag("--jsonl", jsonl, "print one JSON object per update")->excludes(q);

  vantage::controller::ExperimentOptions experiment;
  std::string experiment_out;
  auto* experiment_cmd =
      app.add_subcommand("experiment", "run a suite of closed loops, write the paper's tables");
  experiment_cmd->add_option("suite", experiment.suite, "experiment suite (YAML)")->required();
  experiment_cmd->add_option("--out", experiment_out,
                             "results directory (default results/<suite>-<time>)");
  experiment_cmd->add_option("--jobs", experiment.jobs, "runs at the same time (default 1)")
      ->check(CLI::PositiveNumber);

  std::string eval_config, eval_map;
  std::vector<std::string> eval_overrides;
  auto* eval_cmd = app.add_subcommand(
      "evaluate", "measure a map (e.g. vantage_controller's map.vmap) against the config's scene");
  eval_cmd->add_option("config", eval_config, "run configuration (YAML)")->required();
  eval_cmd->add_option("map", eval_map, "map file (map.vmap)")->required();
  eval_cmd->add_option("--set", eval_overrides, "override a config key: key=value (repeatable)");

  std::string report_dir;
  auto* report_cmd = app.add_subcommand(
      "report", "rebuild report.html of a results folder (a run's or an experiment's)");
  report_cmd->add_option("dir", report_dir, "results folder")->required();

  std::string scene, pose, render_out;
  auto* render_cmd = app.add_subcommand("render", "render a scene from a pose: depth, color, PNGs");
  render_cmd->add_option("--scene", scene, "scene file (YAML)")->required();
  render_cmd->add_option("--pose", pose, "camera body pose x,y,z,roll,pitch,yaw (m, rad)")
      ->required();
  render_cmd->add_option("--out", render_out, "output directory")->required();

  std::string oracle_config, oracle_out;
  std::vector<std::string> oracle_overrides;
  auto* oracle_cmd = app.add_subcommand(
      "oracle", "the views and tour an omniscient robot would need (oracle.json)");
  oracle_cmd->add_option("config", oracle_config, "run configuration (YAML)")->required();
  oracle_cmd->add_option("--set", oracle_overrides, "override a config key: key=value");
  oracle_cmd->add_option("--out", oracle_out, "output directory (default results/<config>-oracle)");
  vantage::controller::OracleConfig oracle;
  oracle_cmd->add_option("--step", oracle.position_step_m,
                         "lattice step of the candidate camera positions, m (default 0.5)");

  int gen_rooms = 4;
  std::uint64_t gen_seed = 1;
  std::string gen_out;
  auto* scene_cmd = app.add_subcommand("scene", "scene files");
  auto* scene_generate = scene_cmd->add_subcommand(
      "generate", "write a random valid multi-room scene (doorways connected, objects supported)");
  scene_generate->add_option("--rooms", gen_rooms, "number of rooms (1 .. 64)")->required();
  scene_generate->add_option("--seed", gen_seed, "random seed (same seed, same scene)");
  scene_generate->add_option("--out", gen_out, "scene file to write (YAML)")->required();
  scene_cmd->require_subcommand(1);

#ifdef VANTAGE_WITH_DDS
  vantage::telemetry::TelemetryCommandOptions tele;
  auto* tele_cmd = app.add_subcommand("telemetry", "subscribe to a running Vantage over DDS");
  tele_cmd->add_option("--topic", tele.topics, "topic (e.g. vantage/map_stats); default: all");
  tele_cmd->add_option("--format", tele.format, "text or jsonl")
      ->check(CLI::IsMember({"text", "jsonl"}));
  tele_cmd->add_option("--count", tele.count, "exit 0 after N samples of each topic");
  tele_cmd->add_option("--timeout", tele.timeout_s, "seconds; non-zero exit on time-out");
  tele_cmd->add_option("--domain", tele.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  tele_cmd->add_option("--cpu", tele.cpu, "CPU for the subscriber and DDS's threads; -1: any");

  std::string sim_config;
  std::vector<std::string> sim_overrides;
  vantage::controller::SimRobotOptions sim;
  auto* sim_cmd = app.add_subcommand(
      "sim_robot", "serve a simulated robot over DDS (depth, camera info, pose, clock)");
  sim_cmd->add_option("config", sim_config, "run configuration (YAML)")->required();
  sim_cmd->add_option("--set", sim_overrides, "override a config key: key=value (repeatable)");
  sim_cmd->add_option("--speed", sim.speed, "sim seconds per wall second")
      ->check(CLI::PositiveNumber);
  sim_cmd->add_option("--duration", sim.duration_s, "sim seconds to run; 0: until SIGINT")
      ->check(CLI::NonNegativeNumber);
  auto* start_time =
      sim_cmd->add_option("--start-time", sim.start_time_s, "sim time of the first frame (s)")
          ->check(CLI::NonNegativeNumber);
  sim_cmd->add_flag("--realtime", sim.realtime, "stamps on the system clock (ROS time), speed 1")
      ->excludes(start_time);
  sim_cmd
      ->add_option("--start", sim.start,
                   "start configuration: x,y,z,qw,qx,qy,qz (free-flyer) or joint positions")
      ->delimiter(',');

  std::string security_dir, security_config;
  auto* security_cmd = app.add_subcommand("security", "DDS Security (config/dds/secure.xml)");
  auto* security_init = security_cmd->add_subcommand(
      "init", "make a CA, identities and signed governance and permissions in DIR");
  security_init->add_option("dir", security_dir, "output folder")->required();
  security_init->add_option("--config", security_config,
                            "run configuration whose robot_io topics to permit (default: "
                            "the default topics)");
  security_cmd->require_subcommand(1);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (*run_cmd) {
    run.out_dir = out_dir;
    run.progress = quiet   ? vantage::controller::ProgressStyle::kQuiet
                   : jsonl ? vantage::controller::ProgressStyle::kJsonl
                           : vantage::controller::ProgressStyle::kStatusLine;
    return vantage::controller::run_command(run, std::cout, std::cerr);
  }
  if (*experiment_cmd) {
    experiment.out_dir = experiment_out;
    return vantage::controller::experiment_command(experiment, std::cout, std::cerr);
  }
  if (*eval_cmd)
    return vantage::controller::evaluate_command(eval_config, eval_overrides, eval_map, std::cout,
                                                 std::cerr);
  if (*report_cmd) return vantage::controller::report_command(report_dir, std::cout, std::cerr);
  if (*render_cmd) return vantage::sim::render_command(scene, pose, render_out, std::cerr);
  if (*oracle_cmd)
    return vantage::controller::oracle_command(oracle_config, oracle_overrides, oracle_out, oracle,
                                               std::cout, std::cerr);
  if (*scene_cmd)
    return vantage::sim::scene_generate_command(gen_rooms, gen_seed, gen_out, std::cout, std::cerr);
#ifdef VANTAGE_WITH_DDS
  if (*tele_cmd) return vantage::telemetry::telemetry_command(tele, std::cout, std::cerr);
  if (*sim_cmd)
    return vantage::controller::sim_robot_command(sim_config, sim_overrides, sim, std::cout,
                                                  std::cerr);
  if (*security_cmd) {
    vantage::robot_io::RobotIoConfig io;
    if (!security_config.empty()) {
      try {
        io = vantage::controller::load_run_config(security_config).robot_io;
      } catch (const std::exception& e) {
        std::cerr << "vantage security init: " << e.what() << "\n";
        return 2;
      }
    }
    return vantage::robot_io::security_init_command(security_dir, io, std::cout, std::cerr);
  }
#endif
  return 2;
}
