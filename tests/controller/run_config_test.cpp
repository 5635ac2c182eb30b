#include "vantage/controller/run_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "vantage/controller/run_command.hpp"

namespace vantage::controller {
namespace {

const std::filesystem::path kReduced = "tests/controller/data/reduced_simenv1.yaml";

std::filesystem::path write_config(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "vantage_run_config_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

// Each "key=value" override is rejected with an error naming the key.
void expect_each_override_rejected(std::initializer_list<const char*> overrides) {
  for (const char* bad : overrides) {
    try {
      (void)load_run_config(kReduced, {bad});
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

TEST(RunConfigTest, ValuationOptionsAreReadAndValidated) {
  const RunConfig d = load_run_config(kReduced);
  EXPECT_EQ(d.valuation_options.info_gain.width_px, 160);
  EXPECT_EQ(d.valuation_options.info_gain.height_px, 120);
  EXPECT_DOUBLE_EQ(d.valuation_options.traversal_cost.grid_cell_m, 0.1);
  EXPECT_DOUBLE_EQ(d.valuation_options.traversal_cost.rotation_weight, 0.5);
  EXPECT_DOUBLE_EQ(d.valuation_options.info_traversal_alpha, 0.4);
  const RunConfig c = load_run_config(
      kReduced, {"valuation=info-traversal", "valuation_options.info_gain.width_px=80",
                 "valuation_options.info_gain.max_renders=0",
                 "valuation_options.traversal_cost.grid_cell_m=0.2",
                 "valuation_options.info_traversal.alpha=0.7"});
  EXPECT_EQ(c.valuation_options.info_gain.width_px, 80);
  EXPECT_EQ(c.valuation_options.info_gain.max_renders, 0);
  EXPECT_DOUBLE_EQ(c.valuation_options.traversal_cost.grid_cell_m, 0.2);
  EXPECT_DOUBLE_EQ(c.valuation_options.info_traversal_alpha, 0.7);
  expect_each_override_rejected({"valuation_options.info_traversal.alpha=1.5",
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

}  // namespace
}  // namespace vantage::controller
