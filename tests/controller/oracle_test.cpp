#include "vantage/controller/oracle.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

#include "vantage/common/file_io.hpp"

namespace vantage::controller {
namespace {

const std::filesystem::path kSimenv1 = VANTAGE_SOURCE_DIR "/config/simenv1_free_flyer.yaml";

OracleConfig quick() {
  OracleConfig c;
  c.samples_per_m2 = 100.0;
  return c;
}

TEST(OracleTest, CoversWhatTheCandidatesCanSeeWithATourFromTheStart) {
  const RunConfig config = load_run_config(kSimenv1);
  const OracleResult r = compute_oracle(config, quick());
  EXPECT_GT(r.samples, 500u);
  // The lattice sees nearly all of SIMENV1's observable surface.
  EXPECT_GT(static_cast<double>(r.coverable_samples), 0.95 * static_cast<double>(r.samples));
  EXPECT_LE(r.coverable_samples, r.samples);
  // A set cover: far fewer views than candidates, at least a handful for a room.
  EXPECT_GE(r.views.size(), 5u);
  EXPECT_LT(r.views.size(), r.candidate_views / 10);
  // The tour is at least the straight lines between its views, and its time follows D_map/T_map.
  double straight = 0.0;
  Vec3 at = optical_from_body(sim::load_scene(config.require_scene()).start_pose).translation();
  for (const Isometry3& v : r.views) {
    straight += (v.translation() - at).norm();
    at = v.translation();
  }
  EXPECT_GE(r.distance_m, straight - 1e-9);
  EXPECT_GE(r.distance_me, r.distance_m);
  EXPECT_NEAR(r.time_s,
              (r.distance_me / config.timing.d_map_me + r.views.size()) * config.timing.t_map_s,
              1e-9);
  // Deterministic.
  EXPECT_EQ(oracle_json(config, compute_oracle(config, quick())), oracle_json(config, r));
}

TEST(OracleTest, TheCommandWritesOracleJsonOrOneLineError) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "vantage_oracle_test";
  std::filesystem::remove_all(dir);
  std::ostringstream out, err;
  ASSERT_EQ(oracle_command(kSimenv1, {}, dir, quick(), out, err), 0) << err.str();
  const YAML::Node j = YAML::LoadFile((dir / "oracle.json").string());
  EXPECT_EQ(j["config"].as<std::string>(), "simenv1_free_flyer");
  EXPECT_EQ(j["tour"].size(), j["views"].as<std::size_t>());
  EXPECT_GT(j["distance_m"].as<double>(), 0.0);
  EXPECT_NE(out.str().find("oracle.json"), std::string::npos);
  std::filesystem::remove_all(dir);

  std::ostringstream out2, err2;
  OracleConfig bad = quick();
  bad.position_step_m = 0.0;
  EXPECT_EQ(oracle_command(kSimenv1, {}, dir, bad, out2, err2), 2);
  EXPECT_NE(err2.str().find("--step"), std::string::npos) << err2.str();
  std::ostringstream out3, err3;
  EXPECT_EQ(oracle_command(kSimenv1, {"no_such_key=1"}, dir, quick(), out3, err3), 2);
  const std::string message = err3.str();
  EXPECT_NE(message.find("no_such_key"), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
}

}  // namespace
}  // namespace vantage::controller
