// bench_controller: the controller's latencies in one closed-loop run, both processes on this
// machine (issue 15). `vantage sim_robot` serves the reduced SIMENV1 robot
// (tests/integration/data/reduced_simenv1_robot.yaml) in real time (`--realtime`: stamps on the
// system clock, and the controller without use_sim_time, as on a robot); the controller runs in
// this process (run_controller) with two probes added to its graph:
//  - "probe" (data-driven) sees every frame robot_input passes on, every map snapshot and every
//    view-selection report, and notes the steady-clock time it saw each;
//  - "ticker" (periodic, 1 ms, nothing to do): the runtime's wake-up latency while the closed
//    loop loads both cores.
// Figures (p99 over the run, wall clock):
//  - frame_to_snapshot: a frame received → the first snapshot whose stamp reaches the frame's;
//  - snapshot_to_plan: a snapshot → the first planned report on it (a plan pushed to execution);
//  - sensor_to_command: a frame received → the first plan made on a snapshot holding it;
//  - execution_jitter: execution's steps against its schedule (the clock tick's arrival);
//  - executor_wakeup_loaded: the ticker's steps against its 1 ms schedule;
//  - integration_p99: mapping's step time (the measured integration time).
// With the real-time settings (default; --no-realtime leaves every thread to the default
// scheduler): robot_input, execution, robot_command and the ticker SCHED_FIFO on CPU 1; mapping,
// view selection and the sim robot on the default scheduler.
//
// Usage: bench_controller [--iterations N] [--domain D] [--no-realtime] [--secure DIR]
// (defaults 150 iterations = 30 s, domain 231; 230 with --secure). --secure: both processes on
// config/dds/secure.xml with the profile `vantage security init DIR` made (the sim robot as
// sim_robot, this process as controller): DDS Security's cost. Ends with `summary: <key> =
// <value>` lines.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "child_process.hpp"
#include "vantage/robot_controller/robot_controller.hpp"
#include "vantage/view_selection/view_selection_component.hpp"

namespace {

using namespace vantage;
using perf::percentile;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// What the probe saw: owned by main, since the graph (and the probe in it) goes with the
// executor when run_controller returns.
struct ProbeLog {
  struct Seen {
    double stamp_s;
    std::uint64_t count;
    double wall_s;
  };
  std::vector<Seen> frames, snapshots, plans;
};

// Notes when each frame, map snapshot and plan reached it (wall clock). Its thread only writes
// the log; main reads it after the run.
struct Probe final : runtime::Component {
  explicit Probe(ProbeLog& log) : log_(log) {}
  bool step(runtime::Context&) override {
    bool work = false;
    DepthFramePtr f;
    while (frames.try_pop(f)) {
      log_.frames.push_back({f->stamp_s, f->sequence, seconds(Clock::now())});
      work = true;
    }
    if (auto v = map.read(); v.value != nullptr && v.is_new && *v.value) {
      log_.snapshots.push_back(
          {(*v.value)->stamp_s(), (*v.value)->integration_count(), seconds(Clock::now())});
      work = true;
    }
    if (auto v = report.read(); v.value != nullptr && v.is_new) {
      const auto s = v.value->status;
      if (s == view_selection::UpdateStatus::kSelected ||
          s == view_selection::UpdateStatus::kContinued)
        log_.plans.push_back({v.value->stamp_s, v.value->map_integrations, seconds(Clock::now())});
      work = true;
    }
    return work;
  }
  runtime::InputPort<DepthFramePtr>& frames = add_input<DepthFramePtr>("frames");
  runtime::InputPort<view_selection::SnapshotPtr>& map =
      add_latest_input<view_selection::SnapshotPtr>("map");
  runtime::InputPort<view_selection::ViewSelectionReport>& report =
      add_latest_input<view_selection::ViewSelectionReport>("report");

 private:
  ProbeLog& log_;
};

struct Ticker final : runtime::Component {
  bool step(runtime::Context&) override { return true; }
};

}  // namespace

int main(int argc, char** argv) {
  int iterations = 150;
  int domain = -1;
  bool realtime = true;
  std::string secure_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--iterations" && i + 1 < argc) {
      iterations = std::atoi(argv[++i]);
    } else if (a == "--domain" && i + 1 < argc) {
      domain = std::atoi(argv[++i]);
    } else if (a == "--no-realtime") {
      realtime = false;
    } else if (a == "--secure" && i + 1 < argc) {
      secure_dir = std::filesystem::absolute(argv[++i]).string();
    } else {
      std::fprintf(stderr,
                   "usage: bench_controller [--iterations N] [--domain D] [--no-realtime] "
                   "[--secure DIR]\n");
      return 2;
    }
  }
  if (domain < 0) domain = secure_dir.empty() ? 231 : 230;  // secure governance: ids <= 230
  const std::string config_file =
      perf::source_file("tests/integration/data/reduced_simenv1_robot.yaml").string();
  if (!secure_dir.empty()) {
    const std::string uri =
        "file://" + std::filesystem::absolute(perf::source_file("config/dds/secure.xml")).string();
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
    setenv("VANTAGE_DDS_SECURITY_DIR", secure_dir.c_str(), 1);
    setenv("VANTAGE_DDS_IDENTITY", "sim_robot", 1);  // the child's; this process's after it
  } else if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    const std::string uri =
        "file://" +
        std::filesystem::absolute(perf::source_file("config/dds/loopback.xml")).string();
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }
  const std::string domain_set = "robot_io.domain_id=" + std::to_string(domain);
  testing::ChildProcess sim;
  const std::filesystem::path sim_log =
      std::filesystem::temp_directory_path() / "bench_controller_sim_robot.log";
  if (!sim.start({VANTAGE_BINARY, "sim_robot", config_file, "--realtime", "--set", domain_set},
                 sim_log)) {
    std::fprintf(stderr, "bench_controller: cannot start %s\n", VANTAGE_BINARY);
    return 1;
  }
  if (!secure_dir.empty()) setenv("VANTAGE_DDS_IDENTITY", "controller", 1);
  std::vector<std::string> overrides = {domain_set, "robot_io.use_sim_time=false",
                                        "limits.max_iterations=" + std::to_string(iterations)};
  if (realtime) {
    for (const char* s :
         {"realtime.threads.robot_input.fifo_priority=70", "realtime.threads.robot_input.cpu=1",
          "realtime.threads.execution.fifo_priority=80", "realtime.threads.execution.cpu=1",
          "realtime.threads.robot_command.fifo_priority=75", "realtime.threads.robot_command.cpu=1",
          "realtime.lock_memory=true"})
      overrides.push_back(s);
  }
  const controller::RunConfig config = controller::load_run_config(config_file, overrides);
  ProbeLog probe;
  auto extend = [&](runtime::GraphBuilder& b) {
    b.add<Probe>("probe", {}, probe);
    b.add<Ticker>("ticker", runtime::ScheduleConfig{.period_s = 0.001,
                                                    .fifo_priority = realtime ? 90 : 0,
                                                    .cpu = realtime ? 1 : -1});
    b.connect("robot_input.frames", "probe.frames", {.capacity = 64});
    b.connect("mapping.snapshot", "probe.map");
    b.connect("view_selection.report", "probe.report");
  };
  robot_controller::ControllerOutcome out;
  try {
    out = robot_controller::run_controller(config, std::cerr, {}, extend);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_controller: %s\n", e.what());
    return 1;
  }
  sim.signal(SIGINT);
  (void)sim.wait(10.0);

  // Latencies, from the probe's notes.
  std::vector<double> frame_to_snapshot, snapshot_to_plan, sensor_to_command;
  const auto& frames = probe.frames;
  const auto& snaps = probe.snapshots;
  const auto& plans = probe.plans;
  for (const ProbeLog::Seen& f : frames) {
    auto s = std::find_if(snaps.begin(), snaps.end(), [&](const ProbeLog::Seen& x) {
      return x.stamp_s >= f.stamp_s && x.wall_s >= f.wall_s;
    });
    if (s == snaps.end()) continue;
    frame_to_snapshot.push_back(s->wall_s - f.wall_s);
    auto p = std::find_if(plans.begin(), plans.end(), [&](const ProbeLog::Seen& x) {
      return x.count >= s->count && x.wall_s >= s->wall_s;
    });
    if (p != plans.end()) sensor_to_command.push_back(p->wall_s - f.wall_s);
  }
  std::uint64_t last_count = 0;
  for (const ProbeLog::Seen& p : plans) {
    if (p.count == last_count) continue;  // a plan on a snapshot already planned on
    last_count = p.count;
    auto s = std::find_if(snaps.begin(), snaps.end(),
                          [&](const ProbeLog::Seen& x) { return x.count == p.count; });
    if (s != snaps.end() && p.wall_s >= s->wall_s) snapshot_to_plan.push_back(p.wall_s - s->wall_s);
  }
  const runtime::ComponentStats* exec = nullptr;
  const runtime::ComponentStats* ticker = nullptr;
  const runtime::ComponentStats* mapping = nullptr;
  for (const runtime::ComponentStats& s : out.run.stats) {
    if (s.name == "execution") exec = &s;
    if (s.name == "ticker") ticker = &s;
    if (s.name == "mapping") mapping = &s;
  }
  std::printf(
      "run: %s, %llu iterations, %.1f s wall, %zu frames, %zu snapshots, %zu plans, "
      "real-time settings %s\n",
      out.terminated_because.c_str(), static_cast<unsigned long long>(out.iterations),
      out.runtime_wall_s, frames.size(), snaps.size(), plans.size(), realtime ? "on" : "off");
  std::printf("frame_to_snapshot ms: p50 %.2f p99 %.2f\n", 1e3 * percentile(frame_to_snapshot, 0.5),
              1e3 * percentile(frame_to_snapshot, 0.99));
  std::printf("snapshot_to_plan ms: p50 %.2f p99 %.2f\n", 1e3 * percentile(snapshot_to_plan, 0.5),
              1e3 * percentile(snapshot_to_plan, 0.99));
  std::printf("sensor_to_command ms: p50 %.2f p99 %.2f\n", 1e3 * percentile(sensor_to_command, 0.5),
              1e3 * percentile(sensor_to_command, 0.99));
  std::printf("summary: frame_to_snapshot_p99_ms = %.3f\n",
              1e3 * percentile(frame_to_snapshot, 0.99));
  std::printf("summary: snapshot_to_plan_p99_ms = %.3f\n",
              1e3 * percentile(snapshot_to_plan, 0.99));
  std::printf("summary: sensor_to_command_p99_ms = %.3f\n",
              1e3 * percentile(sensor_to_command, 0.99));
  std::printf("summary: execution_jitter_p99_us = %.1f\n",
              exec ? 1e6 * exec->p99_wakeup_latency_s : -1.0);
  std::printf("summary: executor_wakeup_loaded_p99_us = %.1f\n",
              ticker ? 1e6 * ticker->p99_wakeup_latency_s : -1.0);
  std::printf("summary: integration_p99_ms = %.3f\n", mapping ? 1e3 * mapping->p99_step_s : -1.0);
  return 0;
}
