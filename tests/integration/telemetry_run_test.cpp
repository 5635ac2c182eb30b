// `vantage run` in one process publishes over DDS (loopback profile); `vantage telemetry
// --format jsonl` in another prints what arrives. The poses must agree with series.csv and the
// run summary with metrics.json.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "vantage/common/file_io.hpp"

namespace {

const std::string kBinary = VANTAGE_BINARY;
const std::string kConfig =
    std::string(VANTAGE_SOURCE_DIR) + "/tests/controller/data/reduced_simenv1.yaml";

// The number after "key": in a flat JSON object (jsonl line or metrics.json).
std::string json_value(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  auto at = text.find(k);
  if (at == std::string::npos) return "";
  at += k.size();
  while (at < text.size() && text[at] == ' ') ++at;
  if (text[at] == '"') return text.substr(at + 1, text.find('"', at + 1) - at - 1);
  const auto end = text.find_first_of(",}\n", at);
  return text.substr(at, end - at);
}

class TelemetryRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("CYCLONEDDS_URI",
           ("file://" + std::string(VANTAGE_SOURCE_DIR) + "/config/dds/loopback.xml").c_str(), 1);
    domain_ = 1 + static_cast<int>(::getpid() % 200);
    dir_ = std::filesystem::temp_directory_path() /
           ("vantage_telemetry_run_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  int run(const std::string& out, const std::string& extra, const std::string& config = kConfig) {
    const std::string cmd =
        kBinary + " run " + config +
        " --set limits.max_iterations=60 --set telemetry.domain_id=" + std::to_string(domain_) +
        " " + extra + " --out " + (dir_ / out).string() + " --quiet";
    return std::system(cmd.c_str());
  }
  std::string metrics_without_machine_figures(const std::string& out) {
    std::string m = vantage::read_file(dir_ / out / "metrics.json");
    for (const char* key : {"\"runtime_wall_s\"", "\"peak_rss_mib\"",
                            "\"ground_truth_eval_wall_s\"", "\"ground_truth_eval_fraction\""}) {
      const auto at = m.find(key);
      m.erase(at, m.find('\n', at) - at);
    }
    return m;
  }

  int domain_ = 0;
  std::filesystem::path dir_;
};

TEST_F(TelemetryRunTest, EveryTopicArrivesAndAgreesWithTheResults) {
  // Every topic but object_stats (this run has no object modeling).
  const std::string sub = kBinary +
                          " telemetry --topic camera_pose --topic map_stats --topic "
                          "view_selection_stats --topic component_timing --topic run_summary "
                          "--format jsonl --count 1 --timeout 120 --domain " +
                          std::to_string(domain_);
  FILE* pipe = ::popen(sub.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery
  ASSERT_EQ(run("with", "--set telemetry.enabled=true --set telemetry.camera_pose_rate_hz=10000"),
            0);
  std::string received;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), pipe) != nullptr) received += buf;
  ASSERT_EQ(::pclose(pipe), 0) << received;

  std::map<std::string, std::vector<std::string>> by_topic;
  std::istringstream lines(received);
  for (std::string line; std::getline(lines, line);) {
    by_topic[json_value(line, "topic")].push_back(line);
  }
  for (const char* t : {"vantage/camera_pose", "vantage/map_stats", "vantage/view_selection_stats",
                        "vantage/component_timing", "vantage/run_summary"}) {
    EXPECT_FALSE(by_topic[t].empty()) << t << " never arrived";
  }

  // Every received pose is the pose of a series.csv row of the same iteration.
  const std::string series = vantage::read_file(dir_ / "with" / "series.csv");
  std::vector<std::vector<double>> rows;
  std::istringstream srows(series);
  std::string header;
  std::getline(srows, header);
  for (std::string line; std::getline(srows, line);) {
    std::vector<double> v;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');)
      v.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(v);
  }
  ASSERT_FALSE(rows.empty());
  for (const std::string& pose : by_topic["vantage/camera_pose"]) {
    const double it = std::strtod(json_value(pose, "iteration").c_str(), nullptr);
    const double x = std::strtod(json_value(pose, "x").c_str(), nullptr);
    const double y = std::strtod(json_value(pose, "y").c_str(), nullptr);
    const double z = std::strtod(json_value(pose, "z").c_str(), nullptr);
    bool found = false;
    for (const auto& r : rows)
      found = found || (r[0] == it && r[12] == x && r[13] == y && r[14] == z);
    EXPECT_TRUE(found) << pose;
  }

  // The run summary carries metrics.json.
  const std::string metrics = vantage::read_file(dir_ / "with" / "metrics.json");
  const std::string& summary = by_topic["vantage/run_summary"].front();
  for (const char* key :
       {"iterations", "runtime_virtual_s", "runtime_wall_s", "distance_traveled_m", "view_targets",
        "planning_success_rate", "avg_update_time_s", "surface_coverage", "free_space_completeness",
        "frontier_triangles_remaining", "terminated_because"}) {
    const std::string a = json_value(summary, key), b = json_value(metrics, key);
    if (b.find_first_not_of("0123456789.-+e") == std::string::npos && !b.empty()) {
      EXPECT_EQ(std::strtod(a.c_str(), nullptr), std::strtod(b.c_str(), nullptr)) << key;
    } else {
      EXPECT_EQ(a, b) << key;
    }
  }
  // ... and the whole of it, every figure included.
  std::string one_line;
  for (const char c : metrics) {
    if (c != '\n') one_line += c;
  }
  EXPECT_NE(summary.find("\"metrics\":" + one_line), std::string::npos) << summary;
}

// std::strtod of the value after "key": (0 when absent).
double json_number(const std::string& text, const std::string& key) {
  return std::strtod(json_value(text, key).c_str(), nullptr);
}

// A run with object modeling (a reduced SIMENV2 against a reduced SIMENV0 background) publishes
// vantage/object_stats: what object modeling knows after each frame.
TEST_F(TelemetryRunTest, ObjectStatsArriveFromARunWithObjectModeling) {
  const std::string data = std::string(VANTAGE_SOURCE_DIR) + "/tests/controller/data/";
  ASSERT_EQ(run("background", "", data + "reduced_simenv0.yaml"), 0);
  const std::string sub = kBinary + " telemetry --topic object_stats --format jsonl --timeout 60 " +
                          "--domain " + std::to_string(domain_);
  FILE* pipe = ::popen(sub.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery
  ASSERT_EQ(run("objects",
                "--set telemetry.enabled=true --set telemetry.object_stats_rate_hz=10000 "
                "--set valuation=combined-chdet-camdist --set object_modeling.background_map=" +
                    (dir_ / "background" / "map.vmap").string(),
                data + "reduced_simenv2_objects.yaml"),
            0);
  // The subscriber records for its whole time-out; a run's last samples are long in by then.
  std::string received;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), pipe) != nullptr) received += buf;
  ASSERT_EQ(::pclose(pipe), 0) << received;

  std::vector<std::string> samples;
  std::istringstream lines(received);
  for (std::string line; std::getline(lines, line);) {
    if (json_value(line, "topic") == "vantage/object_stats") samples.push_back(line);
  }
  ASSERT_GE(samples.size(), 10u) << received;
  const std::string metrics = vantage::read_file(dir_ / "objects" / "metrics.json");
  double previous_frames = 0.0;
  bool scored = false, found = false;
  for (const std::string& s : samples) {
    const double frames = json_number(s, "frames");
    EXPECT_GT(frames, previous_frames) << s;  // one sample per frame, in order
    previous_frames = frames;
    EXPECT_LE(json_number(s, "objects_complete"), json_number(s, "objects")) << s;
    EXPECT_LE(json_number(s, "map_iteration"), json_number(metrics, "iterations")) << s;
    EXPECT_GT(json_number(s, "evidence_pixels"), 0.0) << s;
    EXPECT_LE(json_number(s, "evidence_pixels"), 160.0 * 120.0) << s;
    EXPECT_GT(json_number(s, "detect_s"), 0.0) << s;
    EXPECT_GT(json_number(s, "fuse_s"), 0.0) << s;
    scored = scored || json_number(s, "near_changed_frontier") >= 0.0;
    found = found || (json_number(s, "objects") > 0 && json_number(s, "object_area_m2") > 0.0 &&
                      json_number(s, "likely_changed_triangles") > 0);
  }
  EXPECT_TRUE(scored) << "no sample carries the §7.3 score";
  EXPECT_TRUE(found) << "no sample has an object";
}

TEST_F(TelemetryRunTest, PublishingWithoutSubscriberChangesNoResult) {
  ASSERT_EQ(run("on", "--set telemetry.enabled=true"), 0);
  ASSERT_EQ(run("off", "--set telemetry.enabled=false"), 0);
  EXPECT_EQ(metrics_without_machine_figures("on"), metrics_without_machine_figures("off"));
}

TEST_F(TelemetryRunTest, BadProfileIsAOneLineErrorAtStart) {
  setenv("CYCLONEDDS_URI", "file:///nonexistent/profile.xml", 1);
  const std::string cmd = kBinary + " run " + kConfig + " --set telemetry.enabled=true --out " +
                          (dir_ / "bad").string() + " --quiet 2>" + (dir_ / "err.txt").string();
  EXPECT_NE(std::system(cmd.c_str()), 0);
  const std::string err = vantage::read_file(dir_ / "err.txt");
  EXPECT_NE(err.find("vantage run:"), std::string::npos) << err;
  EXPECT_NE(err.find("cannot start DDS"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "bad" / "metrics.json"));
}

}  // namespace
