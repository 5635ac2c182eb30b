#include "vantage/telemetry/telemetry_command.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"
#include "vantage/telemetry/telemetry_hub.hpp"

namespace vantage::telemetry {
namespace {

using namespace testing;
using Clock = std::chrono::steady_clock;

// The number after "key": in a jsonl line, parsed with strtod.
double json_number(const std::string& line, const std::string& key) {
  const std::string pattern = "\"" + key + "\":";
  const std::size_t at = line.find(pattern);
  EXPECT_NE(at, std::string::npos) << key << " in " << line;
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  return std::strtod(line.c_str() + at + pattern.size(), nullptr);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(TelemetryFormat, JsonlUsesTheMetricsJsonKeys) {
  RunSummarySample s;
  s.config = "a \"b\"\\c\n";
  s.iterations = 12;
  s.runtime_virtual_s = 1.5;
  s.runtime_wall_s = 0.25;
  s.distance_traveled_m = 2;
  s.distance_traveled_me = 3;
  s.view_targets = 4;
  s.planning_success_rate = 0.5;
  s.avg_update_time_s = 0.125;
  s.surface_coverage = 0.75;
  s.free_space_completeness = 0.875;
  s.frontier_triangles_remaining = 9;
  s.terminated_because = "no_frontier_left";
  s.metrics_json = "{\n  \"iterations\": 12\n}\n";  // metrics.json, printed on one line
  EXPECT_EQ(format_jsonl(s),
            "{\"topic\":\"vantage/run_summary\",\"config\":\"a \\\"b\\\"\\\\c\\n\","
            "\"iterations\":12,\"runtime_virtual_s\":1.5,\"runtime_wall_s\":0.25,"
            "\"distance_traveled_m\":2,\"distance_traveled_me\":3,\"view_targets\":4,"
            "\"planning_success_rate\":0.5,\"avg_update_time_s\":0.125,\"surface_coverage\":0.75,"
            "\"free_space_completeness\":0.875,\"frontier_triangles_remaining\":9,"
            "\"terminated_because\":\"no_frontier_left\",\"metrics\":{  \"iterations\": 12}}");
}

TEST(TelemetryFormat, NumbersReadBackToTheSameDouble) {
  const CameraPoseSample p = camera_pose();
  const std::string line = format_jsonl(p);
  EXPECT_EQ(line.rfind("{\"topic\":\"vantage/camera_pose\",", 0), 0u) << line;
  EXPECT_EQ(json_number(line, "stamp_s"), p.stamp_s);
  EXPECT_EQ(json_number(line, "x"), p.x);
  EXPECT_EQ(json_number(line, "y"), p.y);
  EXPECT_EQ(json_number(line, "z"), p.z);
  EXPECT_EQ(json_number(line, "qw"), p.qw);
  EXPECT_EQ(json_number(line, "qy"), p.qy);
  EXPECT_EQ(json_number(line, "qz"), p.qz);  // subnormal
  EXPECT_NE(line.find("\"iteration\":" + std::to_string(p.iteration) + ","), std::string::npos);

  const MapStatsSample m = map_stats();
  const std::string map_line = format_jsonl(m);
  EXPECT_NE(map_line.find("\"surface_triangles\":18446744073709551615,"), std::string::npos);
  EXPECT_EQ(json_number(map_line, "stamp_s"), m.stamp_s);
  EXPECT_EQ(json_number(map_line, "surface_coverage"), m.surface_coverage);
}

TEST(TelemetryFormat, NonFiniteIsNullInJsonlAndNanInText) {
  MapStatsSample m;  // coverage figures default to NaN
  m.stamp_s = std::numeric_limits<double>::infinity();
  const std::string json = format_jsonl(m);
  EXPECT_NE(json.find("\"stamp_s\":null,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"surface_coverage\":null,"), std::string::npos) << json;
  const std::string text = format_text(m);
  EXPECT_EQ(text.rfind("vantage/map_stats stamp_s=inf iteration=0 ", 0), 0u) << text;
  EXPECT_NE(text.find(" surface_coverage=nan "), std::string::npos) << text;
}

TEST(TelemetryFormat, TextIsOneLineOfKeyValuePairs) {
  ViewSelectionStatsSample v = view_selection();
  v.updates = 7;
  EXPECT_EQ(format_text(v),
            "vantage/view_selection_stats stamp_s=3 updates=7 targets_tried=100 "
            "rejected_reachability=1 rejected_collision=2 rejected_visibility=3 "
            "rejected_measurability=4 plans_tried=5 plans_succeeded=4 "
            "last_update_duration_s=0.0123 has_target=true target_x=-1.25 target_y=0.5 "
            "target_z=1.75");
  ComponentTimingSample t = component_timing("view selection");
  EXPECT_EQ(format_text(t).rfind("vantage/component_timing component=\"view selection\" ", 0), 0u);
  ObjectStatsSample o = object_stats();
  o.frames = 9;
  EXPECT_EQ(format_text(o),
            "vantage/object_stats stamp_s=7.125 frames=9 map_iteration=311 objects=2 "
            "objects_complete=1 object_frontier_triangles=37 object_area_m2=0.0625 "
            "likely_changed_triangles=4242 near_changed_frontier=-1 added_pixels=1234 "
            "removed_pixels=56 evidence_pixels=300000 detect_s=0.0045 fuse_s=0.00225 "
            "segment_s=0.00675");
  EXPECT_NE(format_jsonl(o).find("\"near_changed_frontier\":-1,"), std::string::npos);
}

TEST(TelemetryCommand, RejectsBadOptions) {
  std::ostringstream out, err;
  TelemetryCommandOptions o;
  o.topics = {"camera_poses"};
  EXPECT_EQ(telemetry_command(o, out, err), kTelemetryExitUsage);
  EXPECT_NE(err.str().find("unknown topic 'camera_poses'"), std::string::npos) << err.str();
  EXPECT_EQ(lines_of(err.str()).size(), 1u);

  err.str("");
  o.topics = {"vantage/camera_pose", "map_stats"};
  o.format = "csv";
  EXPECT_EQ(telemetry_command(o, out, err), kTelemetryExitUsage);
  EXPECT_NE(err.str().find("--format"), std::string::npos) << err.str();

  err.str("");
  o.format = "jsonl";
  o.timeout_s = -1;
  EXPECT_EQ(telemetry_command(o, out, err), kTelemetryExitUsage);

  err.str("");
  o.timeout_s = 0;
  o.cpu = -2;
  EXPECT_EQ(telemetry_command(o, out, err), kTelemetryExitUsage);
  EXPECT_NE(err.str().find("--cpu: expected -1 .. "), std::string::npos) << err.str();
  EXPECT_EQ(lines_of(err.str()).size(), 1u);
  EXPECT_TRUE(out.str().empty());
}

TEST(TelemetryCommand, TimesOutWithExitCode3WhenCountIsNotReached) {
  use_loopback_profile();
  std::ostringstream out, err;
  TelemetryCommandOptions o;
  o.topics = {"map_stats"};
  o.count = 1;
  o.timeout_s = 0.3;
  o.domain_id = test_domain(true);  // nobody publishes there
  const auto start = Clock::now();
  EXPECT_EQ(telemetry_command(o, out, err), kTelemetryExitTimeout);
  EXPECT_GE(seconds_since(start), 0.3);
  EXPECT_NE(err.str().find("timed out after 0.3 s: vantage/map_stats 0/1"), std::string::npos)
      << err.str();

  // count 0: the time-out is the recording's duration, not a failure.
  o.count = 0;
  EXPECT_EQ(telemetry_command(o, out, err), kTelemetryExitOk);
}

// Publishes every topic from this process every 10 ms while `running`.
void publish_until(TelemetryHub& hub, const std::atomic<bool>& finished, double timeout_s) {
  Reporter reporter = hub.make_reporter("test");
  const auto start = Clock::now();
  while (!finished && seconds_since(start) < timeout_s) {
    reporter.report(camera_pose());
    reporter.report(map_stats());
    reporter.report(view_selection());
    reporter.report(component_timing("mapping"));
    reporter.report(object_stats());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

TelemetryConfig fast_config(int domain) {
  TelemetryConfig c;
  c.domain_id = domain;
  c.camera_pose_rate_hz = c.map_stats_rate_hz = c.view_selection_rate_hz = c.timing_rate_hz =
      c.object_stats_rate_hz = 1000;
  return c;
}

TEST(TelemetryCommand, CountsSamplesPerRequestedTopic) {
  use_loopback_profile();
  TelemetryHub hub(fast_config(test_domain()));
  std::ostringstream out, err;
  TelemetryCommandOptions o;
  o.topics = {"camera_pose", "vantage/component_timing"};
  o.format = "jsonl";
  o.count = 3;
  o.timeout_s = 30;
  o.domain_id = test_domain();
  std::atomic<bool> finished{false};
  int rc = -1;
  std::thread command([&] {
    rc = telemetry_command(o, out, err);
    finished = true;
  });
  publish_until(hub, finished, 40.0);
  command.join();
  ASSERT_EQ(rc, kTelemetryExitOk) << err.str();
  std::size_t poses = 0, timings = 0;
  for (const std::string& line : lines_of(out.str())) {
    if (line == format_jsonl(camera_pose())) ++poses;
    if (line == format_jsonl(component_timing("mapping"))) ++timings;
    EXPECT_EQ(line.find("map_stats"), std::string::npos) << "not subscribed: " << line;
  }
  EXPECT_GE(poses, 3u);
  EXPECT_GE(timings, 3u);
}

// Runs bin/vantage_telemetry with `args` in a thread; output goes to files.
struct ToolRun {
  explicit ToolRun(const std::string& args) {
    const std::string stem =
        (std::filesystem::temp_directory_path() /
         ("vantage_telemetry_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++)))
            .string();
    out_path = stem + ".out";
    err_path = stem + ".err";
    command = std::string(VANTAGE_TELEMETRY_TOOL) + " " + args + " >" + out_path + " 2>" + err_path;
    thread = std::thread([this] {
      const int status = std::system(command.c_str());
      rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      finished = true;
    });
  }
  ~ToolRun() {
    if (thread.joinable()) thread.join();
    std::filesystem::remove(out_path);
    std::filesystem::remove(err_path);
  }
  void wait() { thread.join(); }
  std::string out() const { return read_file(out_path); }
  std::string err() const { return read_file(err_path); }

  static inline int counter = 0;
  std::string out_path, err_path, command;
  std::atomic<bool> finished{false};
  int rc = -1;
  std::thread thread;
};

TEST(TelemetryTool, ReceivesEveryTopicExactlyFromAnotherProcess) {
  use_loopback_profile();
  TelemetryHub hub(fast_config(test_domain()));
  ASSERT_TRUE(hub.publish_run_summary(run_summary(), 5.0));
  ToolRun tool("--format jsonl --count 1 --timeout 30 --domain " + std::to_string(test_domain()));
  publish_until(hub, tool.finished, 40.0);
  tool.wait();
  ASSERT_EQ(tool.rc, kTelemetryExitOk) << tool.err();

  const std::set<std::string> expected = {
      format_jsonl(camera_pose()),    format_jsonl(map_stats()),
      format_jsonl(view_selection()), format_jsonl(component_timing("mapping")),
      format_jsonl(object_stats()),   format_jsonl(run_summary())};
  std::set<std::string> got;
  for (const std::string& line : lines_of(tool.out())) got.insert(line);
  for (const std::string& e : expected) EXPECT_EQ(got.count(e), 1u) << "missing " << e;
}

TEST(TelemetryTool, LateJoiningProcessGetsTheRunSummary) {
  use_loopback_profile();
  TelemetryHub hub(fast_config(test_domain()));
  ASSERT_TRUE(hub.publish_run_summary(run_summary(), 5.0));
  ToolRun tool("--topic run_summary --format jsonl --count 1 --timeout 30 --domain " +
               std::to_string(test_domain()));
  tool.wait();
  ASSERT_EQ(tool.rc, kTelemetryExitOk) << tool.err();
  EXPECT_EQ(tool.out(), format_jsonl(run_summary()) + "\n");
}

TEST(TelemetryTool, ExitCodes) {
  use_loopback_profile();
  {
    ToolRun tool("--topic nope");
    tool.wait();
    EXPECT_EQ(tool.rc, kTelemetryExitUsage);
  }
  {
    ToolRun tool("--count");
    tool.wait();
    EXPECT_EQ(tool.rc, kTelemetryExitUsage);
  }
  {
    ToolRun tool("--topic map_stats --count 1 --timeout 0.2 --domain " +
                 std::to_string(test_domain(true)));
    tool.wait();
    EXPECT_EQ(tool.rc, kTelemetryExitTimeout) << tool.err();
  }
}

}  // namespace
}  // namespace vantage::telemetry
