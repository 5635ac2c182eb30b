#include "vantage/controller/run_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/run_command.hpp"

namespace vantage::controller {
namespace {

const std::filesystem::path kReduced = "tests/controller/data/reduced_simenv1.yaml";
const std::filesystem::path kReducedArm = "tests/controller/data/reduced_simenv1_arm.yaml";

std::filesystem::path write_config(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "vantage_run_config_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

// Each "key=value" override is rejected with an error naming the key.
void expect_each_override_rejected(std::initializer_list<const char*> overrides,
                                   const std::filesystem::path& config = kReduced) {
  for (const char* bad : overrides) {
    try {
      (void)load_run_config(config, {bad});
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(RunConfigTest, LoadsTheShippedConfigs) {
  for (const char* f : {"config/simenv0_free_flyer.yaml", "config/simenv1_free_flyer.yaml",
                        "config/simenv2_free_flyer.yaml"}) {
    const RunConfig c = load_run_config(f);
    EXPECT_TRUE(std::filesystem::exists(c.scene)) << c.scene;
    EXPECT_EQ(c.valuation, "distance-to-cam");
    EXPECT_DOUBLE_EQ(c.timing.d_map_me, 0.02);
    EXPECT_EQ(c.timing.plan_queue_k, 2);
  }
}

TEST(RunConfigTest, OverridesApplyAndAreValidated) {
  const RunConfig c = load_run_config(kReduced, {"valuation=random-frontier", "seed=9"});
  EXPECT_EQ(c.valuation, "random-frontier");
  EXPECT_EQ(c.seed, 9u);
  EXPECT_THROW(load_run_config(kReduced, {"map.voxel_size_m=-1"}), ConfigError);
  EXPECT_THROW(load_run_config(kReduced, {"valuation=nope"}), ConfigError);
  EXPECT_THROW(load_run_config(kReduced, {"timing.mode=fast"}), ConfigError);
}

TEST(RunConfigTest, UnknownKeyIsOneLineNamingFileLineAndKey) {
  const auto f = write_config("typo.yaml", "scene: x.yaml\nseed: 1\nvaluaton: distance-to-cam\n");
  std::ostringstream out, err;
  EXPECT_EQ(run_command({f, {}, {}, ProgressStyle::kQuiet}, out, err), 2);
  const std::string msg = err.str();
  EXPECT_NE(msg.find("typo.yaml:3: valuaton: unknown key"), std::string::npos) << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
}

TEST(RunConfigTest, MissingSceneIsOneLine) {
  const auto f = write_config("noscene.yaml", "scene: does_not_exist.yaml\n");
  std::ostringstream out, err;
  EXPECT_EQ(run_command({f, {}, {}, ProgressStyle::kQuiet}, out, err), 2);
  const std::string msg = err.str();
  EXPECT_NE(msg.find("does_not_exist.yaml"), std::string::npos) << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
}

// vantage_controller's configs may leave the scene out; vantage run then says it needs one.
TEST(RunConfigTest, ASceneIsNeededOnlyByWhatSimulates) {
  const auto f =
      write_config("robot.yaml", "map: {bounds_min_m: [-1, -1, 0], bounds_max_m: [1, 1, 2]}\n");
  const RunConfig c = load_run_config(f);
  EXPECT_TRUE(c.scene.empty());
  EXPECT_TRUE(c.map_bounds_given);
  EXPECT_EQ(c.map.bounds_m.max_m, Vec3(1, 1, 2));
  EXPECT_THROW(
      {
        try {
          (void)c.require_scene();
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("robot.yaml: scene: expected a scene file"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      ConfigError);
  std::ostringstream out, err;
  EXPECT_EQ(run_command({f, {}, {}, ProgressStyle::kQuiet}, out, err), 2);
  EXPECT_NE(err.str().find("scene: expected a scene file"), std::string::npos) << err.str();
  EXPECT_FALSE(load_run_config(kReduced).map_bounds_given);
}

TEST(RunConfigTest, RealtimeSettingsApplyToTheNamedComponents) {
  const auto f = write_config("rt.yaml",
                              "realtime:\n"
                              "  lock_memory: true\n"
                              "  threads:\n"
                              "    execution: {fifo_priority: 80, cpu: 1, deadline_s: 0.01}\n"
                              "    robot_input: {fifo_priority: 70}\n");
  const RunConfig c = load_run_config(f);
  EXPECT_TRUE(c.realtime.lock_memory);
  const runtime::ScheduleConfig e = c.realtime.schedule("execution", {.period_s = 0.2});
  EXPECT_EQ(e.period_s, 0.2);
  EXPECT_EQ(e.fifo_priority, 80);
  EXPECT_EQ(e.cpu, 1);
  EXPECT_EQ(e.deadline_s, 0.01);
  EXPECT_EQ(c.realtime.schedule("robot_input", {}).cpu, -1);
  EXPECT_EQ(c.realtime.schedule("mapping", {}).fifo_priority, 0);
  for (const char* bad :
       {"realtime: {threads: {planner: {cpu: 0}}}\n",
        "realtime: {threads: {execution: {fifo_priority: 100}}}\n",
        "realtime: {threads: {execution: {cpu: -2}}}\n", "realtime: {lock: true}\n"}) {
    EXPECT_THROW(load_run_config(write_config("bad_rt.yaml", bad)), ConfigError) << bad;
  }
}

TEST(RunConfigTest, ValuationOptionsAreReadAndValidated) {
  const RunConfig d = load_run_config(kReduced);
  EXPECT_EQ(d.valuation_options.info_gain.width_px, 160);
  EXPECT_EQ(d.valuation_options.info_gain.height_px, 120);
  EXPECT_DOUBLE_EQ(d.valuation_options.traversal_cost.grid_cell_m, 0.1);
  EXPECT_DOUBLE_EQ(d.valuation_options.traversal_cost.rotation_weight, 0.5);
  EXPECT_DOUBLE_EQ(d.valuation_options.info_traversal_alpha, 0.4);
  EXPECT_DOUBLE_EQ(d.valuation_options.combined_distance_unit_m, 1.0);
  const RunConfig c = load_run_config(
      kReduced, {"valuation=info-traversal", "valuation_options.info_gain.width_px=80",
                 "valuation_options.info_gain.max_renders=0",
                 "valuation_options.traversal_cost.grid_cell_m=0.2",
                 "valuation_options.info_traversal.alpha=0.7",
                 "valuation_options.combined_chdet_camdist.distance_unit_m=0.1"});
  EXPECT_EQ(c.valuation_options.info_gain.width_px, 80);
  EXPECT_EQ(c.valuation_options.info_gain.max_renders, 0);
  EXPECT_DOUBLE_EQ(c.valuation_options.traversal_cost.grid_cell_m, 0.2);
  EXPECT_DOUBLE_EQ(c.valuation_options.info_traversal_alpha, 0.7);
  EXPECT_DOUBLE_EQ(c.valuation_options.combined_distance_unit_m, 0.1);
  expect_each_override_rejected({"valuation_options.combined_chdet_camdist.distance_unit_m=0",
                                 "valuation_options.info_traversal.alpha=1.5",
                                 "valuation_options.info_gain.width_px=0",
                                 "valuation_options.traversal_cost.grid_cell_m=0.001",
                                 "valuation_options.traversal_cost.rotation_weight=-1",
                                 "valuation_options.info_gain.colour=1"});
}

// Every key of docs/telemetry.md's table is a run-config key (the hub's TelemetryConfig reads the
// same set), validated the same way.
TEST(RunConfigTest, TelemetryKeysAreReadAndValidated) {
  const RunConfig d = load_run_config(kReduced);
  EXPECT_TRUE(d.telemetry.wake_on_report);
  EXPECT_DOUBLE_EQ(d.telemetry.drain_period_s, 0.0005);
  EXPECT_EQ(d.telemetry.cpu, -1);
  const RunConfig c =
      load_run_config(kReduced, {"telemetry.wake_on_report=false", "telemetry.drain_period_s=0.002",
                                 "telemetry.cpu=0", "telemetry.domain_id=7"});
  EXPECT_FALSE(c.telemetry.wake_on_report);
  EXPECT_DOUBLE_EQ(c.telemetry.drain_period_s, 0.002);
  EXPECT_EQ(c.telemetry.cpu, 0);
  EXPECT_EQ(c.telemetry.domain_id, 7);
  expect_each_override_rejected({"telemetry.cpu=-2", "telemetry.cpu=100000",
                                 "telemetry.drain_period_s=0", "telemetry.wake_on_report=often"});
}

TEST(RunConfigTest, StandoffsOutsideTheCameraRangeAreRejected) {
  EXPECT_THROW(load_run_config(kReduced, {"view_selection.standoffs_m=[0.2]"}), ConfigError);
}

TEST(RunConfigTest, LoadsTheArmConfigs) {
  for (const char* f : {"config/simenv1_arm.yaml", "config/simenv2_arm.yaml"}) {
    const RunConfig c = load_run_config(f);
    EXPECT_EQ(c.robot, "arm");
    EXPECT_TRUE(std::filesystem::exists(c.arm.description)) << c.arm.description;
    EXPECT_EQ(c.arm.start_configuration.size(), 7u);
    EXPECT_NEAR(c.arm.T_W_base.translation().z(), 0.746, 1e-12);
    EXPECT_EQ(c.view_selection.path_planner.method, view_selection::PathPlannerMethod::kRrtConnect);
    EXPECT_TRUE(c.arm.ik_keeps_seed_roll);
    EXPECT_TRUE(c.view_selection.return_to_start_when_stuck);
  }
  EXPECT_FALSE(
      load_run_config(kReducedArm, {"arm.ik_keeps_seed_roll=false"}).arm.ik_keeps_seed_roll);
  EXPECT_EQ(load_run_config(kReducedArm, {"view_selection.path_planner.rrt_max_time_s=0.1"})
                .view_selection.path_planner.rrt_max_time_s,
            0.1);
}

TEST(RunConfigTest, ArmKeysAreValidated) {
  expect_each_override_rejected(
      {"arm.sphere_padding_m=-0.1", "arm.plant.step_s=0", "arm.plant.step_s=0.01",
       "arm.ik_restarts=-1", "arm.observable_min_gain=2", "arm.bogus=1",
       "arm.ik_keeps_seed_roll=sometimes", "view_selection.path_planner.rrt_max_time_s=-1",
       "view_selection.path_planner.rrt_range=0"},
      kReducedArm);
  // The arm's keys make no sense for the free-flyer, and an arm needs its description.
  for (const char* bad : {"robot_description=robots/wam7.urdf", "arm.dynamics=false"}) {
    try {
      (void)load_run_config(kReduced, {bad});
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("robot: arm only"), std::string::npos) << e.what();
    }
  }
  try {
    (void)load_run_config(kReduced, {"robot=arm"});
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_description"), std::string::npos) << e.what();
  }
}

// Errors found when the run is set up (the URDF and the start configuration against it) name
// the file and the key as well.
TEST(RunConfigTest, BadArmStartIsOneLineNamingTheKey) {
  auto error_of_run = [](const std::vector<std::string>& overrides) {
    try {
      (void)run_closed_loop(load_run_config(kReducedArm, overrides));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string msg = error_of_run({"robot_start_configuration=[0, 0, 0]"});
  EXPECT_NE(msg.find("robot_start_configuration: expected 7 joint positions"), std::string::npos)
      << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  msg = error_of_run({"robot_start_configuration=[0, 2.5, 0, 0, 0, 0, 0]"});
  EXPECT_NE(msg.find("joint 'wam_j2' within [-2, 2] (got 2.5)"), std::string::npos) << msg;
  msg = error_of_run({"robot_description=missing.urdf"});
  EXPECT_NE(msg.find("missing.urdf"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

}  // namespace
}  // namespace vantage::controller
