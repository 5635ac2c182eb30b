#include "vantage/controller/experiment_suite.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "vantage/common/yaml_reader.hpp"

namespace vantage::controller {
namespace {

const std::filesystem::path kSmoke = "config/experiments/smoke.yaml";
const std::string kConfig =
    std::filesystem::absolute("config/experiments/smoke_simenv1.yaml").string();

std::filesystem::path write_suite(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "vantage_experiment_suite_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

// The message of the ConfigError that `f` throws; checks that it is one line.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

std::string block(const std::string& rest) {
  return "runs:\n  - configs: [" + kConfig + "]\n" + rest;
}

TEST(ExperimentSuiteTest, SmokeSuiteExpandsTheCrossProduct) {
  const Suite s = load_suite(kSmoke);
  EXPECT_EQ(s.name, "smoke");
  EXPECT_EQ(s.paper_table, PaperTable::kTable1);
  ASSERT_EQ(s.runs.size(), 6u);
  EXPECT_EQ(s.runs[0].name, "smoke_simenv1-random-frontier-s1");
  EXPECT_EQ(s.runs[1].name, "smoke_simenv1-random-frontier-s2");
  EXPECT_EQ(s.runs[2].name, "smoke_simenv1-distance-to-cam-s1");
  EXPECT_EQ(s.runs[5].name, "smoke_simenv1-info-traversal-s1");
  EXPECT_EQ(s.runs[1].group, "random-frontier");
  EXPECT_EQ(s.runs[1].overrides, (std::vector<std::string>{"valuation=random-frontier", "seed=2"}));
  const std::vector<RunConfig> configs = validate_suite(s);
  ASSERT_EQ(configs.size(), 6u);
  EXPECT_EQ(configs[1].valuation, "random-frontier");
  EXPECT_EQ(configs[1].seed, 2u);
  EXPECT_EQ(configs[2].valuation, "distance-to-cam");
  EXPECT_EQ(configs[2].seed, 1u);
}

TEST(ExperimentSuiteTest, PaperSuitesListFiveValuationsAtFullScale) {
  const Suite t1 = load_suite("config/experiments/table1.yaml");
  const Suite t2 = load_suite("config/experiments/table2.yaml");
  EXPECT_EQ(t1.paper_table, PaperTable::kTable1);
  EXPECT_EQ(t2.paper_table, PaperTable::kTable2);
  EXPECT_EQ(t1.runs.size(), 15u);
  EXPECT_EQ(t2.runs.size(), 5u);
  EXPECT_EQ(t1.runs[14].name, "simenv1_free_flyer-info-traversal-s3");
  EXPECT_EQ(t2.runs[2].name, "simenv2_free_flyer-info-gain-s1");
  EXPECT_EQ(t1.runs[0].overrides.front(), "telemetry.enabled=false");
}

TEST(ExperimentSuiteTest, ArmSuitesAreTheTwoValuationsOfTablesThreeAndFour) {
  const Suite t3 = load_suite("config/experiments/table3.yaml");
  const Suite t4 = load_suite("config/experiments/table4.yaml");
  EXPECT_EQ(t3.paper_table, PaperTable::kTable3);
  EXPECT_EQ(t4.paper_table, PaperTable::kTable4);
  EXPECT_EQ(t3.runs.size(), 6u);
  EXPECT_EQ(t4.runs.size(), 2u);
  EXPECT_EQ(t3.runs[5].name, "simenv1_arm-info-gain-s3");
  EXPECT_EQ(t4.runs[0].name, "simenv2_arm-distance-to-cam-s1");
  // Every run is checked before the first starts, the arm's URDF and start included.
  EXPECT_EQ(validate_suite(t3).size(), 6u);
}

TEST(ExperimentSuiteTest, TheApartmentSuiteComparesTheTwoSelectionsOnThreeSeeds) {
  const Suite s = load_suite("config/experiments/apartment.yaml");
  EXPECT_EQ(s.paper_table, PaperTable::kNone);
  ASSERT_EQ(s.runs.size(), 6u);
  EXPECT_EQ(s.runs[0].name, "apartment_free_flyer-distance-to-cam-s1");
  EXPECT_EQ(s.runs[5].name, "apartment_free_flyer-global-tour-s3");
  EXPECT_EQ(validate_suite(s).size(), 6u);
}

TEST(ExperimentSuiteTest, TheGeneratedSuiteRunsBothSelectionsOnTenScenes) {
  const Suite s = load_suite("config/experiments/generated.yaml");
  ASSERT_EQ(s.runs.size(), 20u);
  EXPECT_EQ(s.runs[0].name, "generated_free_flyer-distance-to-cam-s1-rooms4-seed1");
  EXPECT_EQ(s.runs[19].name, "generated_free_flyer-global-tour-s1-rooms4-seed10");
  const std::vector<RunConfig> configs = validate_suite(s);  // every scene file loads
  ASSERT_EQ(configs.size(), 20u);
  EXPECT_NE(configs[0].scene, configs[19].scene);
}

TEST(ExperimentSuiteTest, SetFlattensNestedKeysAndTagsTellBlocksApart) {
  const Suite s = load_suite(write_suite(
      "set.yaml", "name: mine\n" +
                      block("    valuations: [distance-to-cam]\n    seeds: [4]\n"
                            "    set: {limits: {max_iterations: 40}, "
                            "view_selection.standoffs_m: [0.6, 1.0]}\n") +
                      "  - configs: [" + kConfig +
                      "]\n    valuations: [distance-to-cam]\n    seeds: [4]\n    tag: b\n"));
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(s.paper_table, PaperTable::kNone);
  EXPECT_EQ(s.runs[0].overrides, (std::vector<std::string>{"limits.max_iterations=40",
                                                           "view_selection.standoffs_m=[0.6, 1.0]",
                                                           "valuation=distance-to-cam", "seed=4"}));
  EXPECT_EQ(s.runs[1].name, "smoke_simenv1-distance-to-cam-s4-b");
  EXPECT_EQ(s.runs[1].group, "distance-to-cam · b");
  const std::vector<RunConfig> configs = validate_suite(s);
  EXPECT_EQ(configs[0].limits.max_iterations, 40u);
  EXPECT_EQ(configs[1].limits.max_iterations, 0u);
  EXPECT_EQ(configs[0].view_selection.standoffs_m, (std::vector<double>{0.6, 1.0}));
}

TEST(ExperimentSuiteTest, UnknownKeysNameFileLineAndKey) {
  const auto top = write_suite("top.yaml", "nmae: x\n" + block("    valuations: [a]\n"));
  std::string msg = error_of([&] { load_suite(top); });
  EXPECT_NE(msg.find(top.string() + ":1: nmae: unknown key"), std::string::npos) << msg;

  const auto in_block =
      write_suite("block.yaml", block("    valuations: [distance-to-cam]\n    seed: [1]\n"));
  msg = error_of([&] { load_suite(in_block); });
  EXPECT_NE(msg.find(in_block.string() + ":4: runs[0].seed: unknown key"), std::string::npos)
      << msg;

  const auto paper = write_suite("paper.yaml", "paper_table: table5\n" + block(""));
  msg = error_of([&] { load_suite(paper); });
  EXPECT_NE(msg.find(":1: paper_table: expected one of table1 | table2 | table3 | table4 | none"),
            std::string::npos)
      << msg;
}

TEST(ExperimentSuiteTest, UnknownValuationFailsAtValidationWithTheRegistrysMessage) {
  const auto file = write_suite(
      "valuation.yaml", block("    valuations:\n      - distance-to-cam\n      - info-gian\n"));
  const Suite s = load_suite(file);  // names are checked against the registry at validation
  const std::string msg = error_of([&] { validate_suite(s); });
  EXPECT_NE(msg.find(file.string() + ":5: runs[0].valuations[1]: unknown valuation 'info-gian' "
                                     "(expected one of "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("distance-to-cam"), std::string::npos) << msg;
}

TEST(ExperimentSuiteTest, MissingConfigNamesTheSuiteLine) {
  const auto file = write_suite(
      "missing.yaml", "runs:\n  - configs: [nope.yaml]\n    valuations: [distance-to-cam]\n");
  const std::string msg = error_of([&] { load_suite(file); });
  EXPECT_NE(msg.find(file.string() + ":2: runs[0].configs[0]: expected an existing run config"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("nope.yaml"), std::string::npos) << msg;
  EXPECT_NE(error_of([] { load_suite("/nonexistent/suite.yaml"); }).find("/nonexistent/suite.yaml"),
            std::string::npos);
}

TEST(ExperimentSuiteTest, BadOverrideFailsAtValidationNamingRunAndKey) {
  const auto file =
      write_suite("override.yaml",
                  block("    valuations: [distance-to-cam]\n    set: {limits.max_iteratons: 5}\n"));
  const Suite s = load_suite(file);
  const std::string msg = error_of([&] { validate_suite(s); });
  EXPECT_NE(msg.find(file.string() + ":2: runs[0].configs[0]: run "
                                     "smoke_simenv1-distance-to-cam-s1: "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("limits.max_iteratons: unknown key"), std::string::npos) << msg;
  const auto range = write_suite(
      "range.yaml", block("    valuations: [distance-to-cam]\n    set: {map.voxel_size_m: 5}\n"));
  EXPECT_NE(error_of([&] { validate_suite(load_suite(range)); }).find("voxel_size_m"),
            std::string::npos);
}

TEST(ExperimentSuiteTest, StructuralErrors) {
  EXPECT_NE(error_of([] {
              load_suite(write_suite("noruns.yaml", "name: x\n"));
            }).find("runs: expected a list of run blocks"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              load_suite(write_suite("novals.yaml", block("")));
            }).find("runs[0].valuations: expected a value (this key is required)"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              load_suite(write_suite("emptyseeds.yaml",
                                     block("    valuations: [distance-to-cam]\n    seeds: []\n")));
            }).find("runs[0].seeds: expected at least one seed"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              load_suite(write_suite("setval.yaml", block("    valuations: [distance-to-cam]\n"
                                                          "    set: {valuation: x}\n")));
            }).find("runs[0].set.valuation: expected a key other than valuation and seed"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              load_suite(write_suite(
                  "dup.yaml", block("    valuations: [distance-to-cam, distance-to-cam]\n")));
            }).find("got run 'smoke_simenv1-distance-to-cam-s1' twice"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              load_suite(write_suite("tag.yaml",
                                     block("    valuations: [distance-to-cam]\n    tag: a/b\n")));
            }).find("runs[0].tag: expected letters"),
            std::string::npos);
}

// background_from: a later block maps against an earlier run's map; it must name such a run.
TEST(ExperimentSuiteTest, BackgroundFromNamesAnEarlierRun) {
  const Suite s = load_suite(write_suite(
      "background.yaml", block("    valuations: [distance-to-cam]\n") + "  - configs: [" + kConfig +
                             "]\n    valuations: [combined-chdet-camdist]\n"
                             "    background_from: smoke_simenv1-distance-to-cam-s1\n"));
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_TRUE(s.runs[0].background_from.empty());
  EXPECT_EQ(s.runs[1].background_from, "smoke_simenv1-distance-to-cam-s1");
  const std::string unknown = error_of([] {
    load_suite(write_suite("background_unknown.yaml",
                           block("    valuations: [distance-to-cam]\n"
                                 "    background_from: smoke_simenv1-distance-to-cam-s1\n")));
  });
  EXPECT_NE(unknown.find("background_from: expected the name of a run of an earlier block"),
            std::string::npos)
      << unknown;
  // An objects suite loads and validates (the background map is only read when the run starts).
  const Suite objects = load_suite("config/experiments/objects.yaml");
  EXPECT_EQ(objects.runs.size(), 5u);
  EXPECT_EQ(objects.runs[2].background_from, "simenv0_free_flyer-distance-to-cam-s1");
  EXPECT_EQ(validate_suite(objects).size(), 5u);
}

}  // namespace
}  // namespace vantage::controller
