// vantage_controller and `vantage sim_robot` in two processes over DDS (loopback profile), on
// sim time faster than real time: the reduced SIMENV1 completes as the in-process `vantage run`
// of the same config does; the controller holds the robot when the sim robot dies and resumes
// when a new one starts from the last state; the sim robot stops when the controller dies.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "child_process.hpp"
#include "sanitizers.hpp"
#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/run_config.hpp"
#include "vantage/mapping/map_file.hpp"
#include "vantage/robot/free_flyer.hpp"
#include "vantage/robot_io/dds_io.hpp"
#include "vantage/robot_io/ros2_messages.hpp"

namespace vantage {
namespace {

using testing::ChildProcess;
using testing::eventually;

const std::string kVantage = VANTAGE_BINARY;
const std::string kController = VANTAGE_CONTROLLER_BINARY;
const std::string kConfig =
    std::string(VANTAGE_SOURCE_DIR) + "/tests/integration/data/reduced_simenv1_robot.yaml";
// Sim seconds per wall second: the completion run (slower in a sanitized build, whose
// controller runs several times slower), and the fault tests.
constexpr double kFastSpeed = 10.0 / testing::kSanitizerSlowdown;
constexpr double kFaultSpeed = 5.0;
// The controller's overrides where the world is slowed by kSanitizerSlowdown.
const std::vector<std::string> kSlowedWorld = {"--set", testing::stretched_stale_timeout_set()};

// The robot's newest pose and sim time as a bystander on the domain sees them.
class Observer {
 public:
  explicit Observer(int domain) : dds_(domain) {
    const robot_io::RobotIoConfig io;
    pose_ = dds_.make_reader(io.pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
                             robot_io::Delivery::kBestEffort, 1);
    clock_ = dds_.make_reader(io.clock_topic, rosgraph_msgs_msg_dds__Clock__desc,
                              robot_io::Delivery::kBestEffort, 1);
    thread_ = std::thread([this] {
      while (!stop_.load()) {
        poll();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    });
  }
  ~Observer() {
    stop_ = true;
    thread_.join();
  }
  bool seen() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return have_pose_;
  }
  Isometry3 pose() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return T_W_B_;
  }
  double time_s() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return time_s_;
  }
  // Stamp of the last pose that differed from the one before (sim time); -1: none yet.
  double last_motion_s() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_motion_s_;
  }

 private:
  void poll() {
    robot_io::take_newest<robot_io::RosPoseStamped>(pose_, [&](const robot_io::RosPoseStamped& m) {
      Isometry3 T;
      double stamp_s = 0.0;
      if (!robot_io::decode_pose(m.pose, T).empty()) return;
      if (!robot_io::decode_time(m.header.stamp, stamp_s).empty()) return;
      std::lock_guard<std::mutex> lock(mutex_);
      if (have_pose_ && !T.isApprox(T_W_B_, 1e-12)) last_motion_s_ = stamp_s;
      T_W_B_ = T;
      have_pose_ = true;
    });
    robot_io::take_newest<robot_io::RosClock>(clock_, [&](const robot_io::RosClock& m) {
      double t = 0.0;
      if (!robot_io::decode_time(m.clock, t).empty()) return;
      std::lock_guard<std::mutex> lock(mutex_);
      time_s_ = std::max(time_s_, t);
    });
  }
  robot_io::RobotIoParticipant dds_;
  dds_entity_t pose_ = 0, clock_ = 0;
  mutable std::mutex mutex_;
  Isometry3 T_W_B_ = Isometry3::Identity();
  bool have_pose_ = false;
  double time_s_ = 0.0;
  double last_motion_s_ = -1.0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class ControllerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("CYCLONEDDS_URI",
           ("file://" + std::string(VANTAGE_SOURCE_DIR) + "/config/dds/loopback.xml").c_str(), 1);
    domain_ = 1 + static_cast<int>(::getpid() % 230);
    dir_ = std::filesystem::temp_directory_path() /
           ("vantage_controller_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  std::string domain_set() const { return "robot_io.domain_id=" + std::to_string(domain_); }

  bool start_sim_robot(ChildProcess& p, const std::string& name, double speed,
                       std::vector<std::string> extra = {}, const std::string& config = kConfig) {
    std::vector<std::string> args = {
        kVantage, "sim_robot", config, "--speed", std::to_string(speed), "--set", domain_set()};
    args.insert(args.end(), extra.begin(), extra.end());
    return p.start(args, dir_ / (name + ".log"));
  }
  bool start_controller(ChildProcess& p, std::vector<std::string> extra = {},
                        const std::string& config = kConfig) {
    std::vector<std::string> args = {
        kController, config,      "--quiet", "--out", (dir_ / "results").string(),
        "--set",     domain_set()};
    args.insert(args.end(), extra.begin(), extra.end());
    return p.start(args, dir_ / "controller.log");
  }
  YAML::Node metrics() const { return YAML::LoadFile((dir_ / "results/metrics.json").string()); }
  void kill_and_resume(double back_m, bool expect_restart);

  int domain_ = 0;
  std::filesystem::path dir_;
};

TEST_F(ControllerTest, TwoProcessesCompleteReducedSimenv1LikeTheInProcessRun) {
  ChildProcess sim, controller;
  ASSERT_TRUE(start_sim_robot(sim, "sim_robot", kFastSpeed));
  ASSERT_TRUE(start_controller(controller, kSlowedWorld));
  const std::optional<int> code = controller.wait(400.0 * testing::kSanitizerSlowdown);
  sim.signal(SIGINT);
  ASSERT_TRUE(code.has_value()) << "the controller did not finish: " << controller.log();
  ASSERT_EQ(*code, 0) << controller.log();
  ASSERT_TRUE(sim.wait(10.0).has_value());

  const YAML::Node m = metrics();
  const std::string why = m["terminated_because"].as<std::string>();
  EXPECT_TRUE(why == "no frontier left" || why == "no frontier that can be planned to") << why;
  const auto images = m["images_received"].as<std::uint64_t>();
  const auto paired = m["frames_paired"].as<std::uint64_t>();
  EXPECT_GE(paired, 500u);
  EXPECT_GE(paired + 5, images) << "images dropped: " << controller.log();
  EXPECT_EQ(m["states_rejected"].as<std::uint64_t>(), 0u);

  // The controller's map against the scene, and the in-process run of the same config.
  const controller::RunConfig config = controller::load_run_config(kConfig);
  const std::filesystem::path map_file = dir_ / "results/map.vmap";
  const controller::MapEvaluation two =
      controller::evaluate_map(config, mapping::read_map_file(map_file), map_file);
  const controller::RunOutcome one = controller::run_closed_loop(config);
  std::printf(
      "two processes: %llu iterations, coverage %.4f, free %.4f, %.1f m, %s, %.1f s wall\n"
      "in process:    %llu iterations, coverage %.4f, free %.4f, %.1f m, %s\n",
      static_cast<unsigned long long>(two.iterations), two.surface_coverage,
      two.free_space_completeness, m["distance_traveled_m"].as<double>(), why.c_str(),
      m["runtime_wall_s"].as<double>(), static_cast<unsigned long long>(one.metrics.iterations),
      one.metrics.surface_coverage, one.metrics.free_space_completeness,
      one.metrics.distance_traveled_m, one.metrics.terminated_because.c_str());
  // Stated tolerance (docs/robot_io.md; the runs behind it in docs/results.md): issue 15's 0.98,
  // within 0.015 of the in-process run; free space within 0.01.
  EXPECT_GE(two.surface_coverage, 0.98);
  EXPECT_NEAR(two.surface_coverage, one.metrics.surface_coverage, 0.015);
  EXPECT_NEAR(two.free_space_completeness, one.metrics.free_space_completeness, 0.01);
  EXPECT_GT(two.iterations, one.metrics.iterations / 3);
  EXPECT_LT(two.iterations, one.metrics.iterations * 3);
}

// The sim robot is killed once the controller has moved it 0.1 m; the controller holds. A new
// one starts where the first stopped, moved back along the way it came by `back_m` (0: where it
// stopped), a sim second later; the controller resumes, from the robot's measured state when it
// is not where execution left it, and drives the robot on.
void ControllerTest::kill_and_resume(double back_m, bool expect_restart) {
  Observer observer(domain_);
  ChildProcess first, controller;
  ASSERT_TRUE(start_sim_robot(first, "sim_robot_1", kFaultSpeed));
  ASSERT_TRUE(start_controller(controller));
  ASSERT_TRUE(eventually([&] { return observer.seen(); }, 20.0)) << first.log();
  const Vec3 start = observer.pose().translation();
  ASSERT_TRUE(eventually([&] { return (observer.pose().translation() - start).norm() > 0.1; },
                         30.0 * testing::kSanitizerSlowdown))
      << "the controller does not drive the robot: " << controller.log();

  first.signal(SIGKILL);
  ASSERT_TRUE(first.wait(5.0).has_value());
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(eventually(
      [&] { return controller.log().find("holding the robot") != std::string::npos; }, 5.0))
      << controller.log();
  const double hold_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("held %.3f s after the sim robot was killed (robot_io.stale_timeout_s 0.5)\n",
              hold_after_s);
  EXPECT_LE(hold_after_s, 0.5 + 0.3);
  EXPECT_NE(controller.log().find("no depth image for"), std::string::npos) << controller.log();

  // A new sim robot where and when the first one stopped.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  Isometry3 last = observer.pose();
  last.translation() += back_m * (start - last.translation()).normalized();
  const robot::Configuration q = robot::FreeFlyer::configuration_from_pose(last);
  std::ostringstream start_arg;
  start_arg.precision(17);
  for (int i = 0; i < q.size(); ++i) start_arg << (i > 0 ? "," : "") << q[i];
  ChildProcess second;
  ASSERT_TRUE(start_sim_robot(
      second, "sim_robot_2", kFaultSpeed,
      {"--start-time", std::to_string(observer.time_s() + 1.0), "--start", start_arg.str()}));
  ASSERT_TRUE(eventually([&] { return controller.log().find("resumed") != std::string::npos; },
                         20.0 * testing::kSanitizerSlowdown))
      << controller.log();
  ASSERT_TRUE(
      eventually([&] { return (observer.pose().translation() - last.translation()).norm() > 0.05; },
                 30.0 * testing::kSanitizerSlowdown))
      << "the robot does not move again: " << controller.log() << second.log();

  controller.signal(SIGINT);
  const std::optional<int> code = controller.wait(30.0);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 128 + SIGINT) << controller.log();
  const YAML::Node m = metrics();
  EXPECT_EQ(m["terminated_because"].as<std::string>(), "interrupted");
  EXPECT_GE(m["holds"].as<int>(), 1);
  if (expect_restart) {
    EXPECT_GE(m["restarts"].as<int>(), 1);
  }
  second.signal(SIGINT);
  ASSERT_TRUE(second.wait(10.0).has_value());
  EXPECT_EQ(second.log().find(" 0 trajectories accepted"), std::string::npos) << second.log();
}

TEST_F(ControllerTest, HoldsWhenTheSimRobotDiesAndResumesWhenANewOneStartsFromTheLastState) {
  kill_and_resume(0.0, false);
}

// 0.3 m back from where it stopped is behind where the run started, where the camera never
// looked: execution restarts from there, and view selection counts the space the robot's body
// takes there as free (it turns, sees and moves on) rather than ending the run for want of a
// plannable frontier, which is what CI saw once (8bcd113) after a restart.
TEST_F(ControllerTest, ResumesFromAMeasuredStateWhereTheMapHasNotLooked) {
  kill_and_resume(0.3, true);
}

TEST_F(ControllerTest, TheSimRobotStopsWithinItsCommandTimeoutWhenTheControllerDies) {
  Observer observer(domain_);
  ChildProcess sim, controller;
  ASSERT_TRUE(start_sim_robot(sim, "sim_robot", kFaultSpeed));
  ASSERT_TRUE(start_controller(controller));
  ASSERT_TRUE(eventually([&] { return observer.seen(); }, 20.0)) << sim.log();
  const Vec3 start = observer.pose().translation();
  ASSERT_TRUE(eventually([&] { return (observer.pose().translation() - start).norm() > 0.1; },
                         30.0 * testing::kSanitizerSlowdown))
      << controller.log();
  controller.signal(SIGKILL);
  ASSERT_TRUE(controller.wait(5.0).has_value());
  const double killed_s = observer.time_s();  // sim time when the controller died
  // Give it twice the command timeout of sim time (and a margin) to come to rest.
  const controller::RunConfig config = controller::load_run_config(kConfig);
  const double timeout_s = config.robot_io.command_timeout_s;
  ASSERT_TRUE(eventually([&] { return observer.time_s() > killed_s + 2 * timeout_s + 1.0; }, 10.0));
  // A trajectory ends a period after its stamp, so the robot stops within a period or two; the
  // command timeout bounds it for any trajectory.
  const double moved_for_s = observer.last_motion_s() - killed_s;
  std::printf("the robot moved %.3f s of sim time after the controller died (timeout %.2f s)\n",
              moved_for_s, timeout_s);
  EXPECT_LE(moved_for_s, timeout_s + config.timing.t_map_s + 1e-6) << sim.log();
  const Vec3 stopped = observer.pose().translation();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_LT((observer.pose().translation() - stopped).norm(), 1e-9) << "it stands still";
  sim.signal(SIGINT);
  ASSERT_TRUE(sim.wait(10.0).has_value());
}

// A fault inside the controller: mapping's steps take longer than its stall timeout (a 0.1 ms
// one), so the first frame ends the run as failed. The controller names the component in
// metrics.json and exits 1, and what it writes at the end is complete.
TEST_F(ControllerTest, AStalledComponentEndsTheRunNamingIt) {
  ChildProcess sim, controller;
  ASSERT_TRUE(start_sim_robot(sim, "sim_robot", kFaultSpeed));
  ASSERT_TRUE(
      start_controller(controller, {"--set", "realtime.threads.mapping.stall_timeout_s=0.0001"}));
  const std::optional<int> code = controller.wait(60.0);
  sim.signal(SIGINT);
  ASSERT_TRUE(code.has_value()) << "the controller did not stop: " << controller.log();
  EXPECT_EQ(*code, 1) << controller.log();
  const YAML::Node m = metrics();
  const std::string why = m["terminated_because"].as<std::string>();
  EXPECT_EQ(why.rfind("failed: component 'mapping' failed in step(): stalled", 0), 0u) << why;
  EXPECT_NE(controller.log().find("stalled"), std::string::npos) << controller.log();
  EXPECT_NO_THROW(mapping::read_map_file(dir_ / "results/map.vmap"));
  // The report of the controller's results, the failure's reason in its table.
  const std::string report = read_file(dir_ / "results/report.html");
  EXPECT_NE(report.find("stalled"), std::string::npos);
  EXPECT_NE(report.find("data-key=\"components[0].name\""), std::string::npos);
  ASSERT_TRUE(sim.wait(10.0).has_value());
}

TEST_F(ControllerTest, ConfigsItCannotRunAreOneLineErrors) {
  const std::string no_bounds =
      std::string(VANTAGE_SOURCE_DIR) + "/tests/controller/data/reduced_simenv1.yaml";
  for (const auto& [config, extra, expected] :
       std::vector<std::tuple<std::string, std::vector<std::string>, std::string>>{
           {no_bounds, {}, "map.bounds_min_m: expected the mapped volume"},
           {kConfig,
            {"--set", "robot_io.start_tolerance_me=0.01"},
            "robot_io.start_tolerance_me: expected more than timing.d_map_me"},
           {kConfig, {"--set", "robot_io.stale_timeout_s=0"}, "robot_io.stale_timeout_s"}}) {
    ChildProcess controller;
    ASSERT_TRUE(start_controller(controller, extra, config));
    const std::optional<int> code = controller.wait(30.0);
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, 2);
    const std::string log = controller.log();
    EXPECT_NE(log.find(expected), std::string::npos) << log;
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  }
}

// The WAM through its Simbody plant: joint states in, joint trajectories out, followed without a
// refusal or a restart for 100 iterations.
TEST_F(ControllerTest, DrivesTheArmWithJointTrajectories) {
  const std::string arm =
      std::string(VANTAGE_SOURCE_DIR) + "/tests/controller/data/reduced_simenv1_arm.yaml";
  // The arm config moves 5 cm per iteration: the start tolerance leaves room for a step or two.
  const std::vector<std::string> common = {"--set", "robot_io.start_tolerance_me=0.12"};
  std::vector<std::string> ctl = common;
  ctl.insert(ctl.end(), kSlowedWorld.begin(), kSlowedWorld.end());
  for (const char* s : {"robot_io.use_sim_time=true", "map.bounds_min_m=[-1,-1,0]",
                        "map.bounds_max_m=[1,1,2]", "limits.max_iterations=100"}) {
    ctl.push_back("--set");
    ctl.push_back(s);
  }
  ChildProcess sim, controller;
  ASSERT_TRUE(
      start_sim_robot(sim, "sim_robot_arm", 2.0 / testing::kSanitizerSlowdown, common, arm));
  ASSERT_TRUE(start_controller(controller, ctl, arm));
  const std::optional<int> code = controller.wait(120.0 * testing::kSanitizerSlowdown);
  sim.signal(SIGINT);
  ASSERT_TRUE(code.has_value()) << controller.log();
  ASSERT_EQ(*code, 0) << controller.log();
  ASSERT_TRUE(sim.wait(30.0).has_value());
  const YAML::Node m = metrics();
  EXPECT_EQ(m["terminated_because"].as<std::string>(), "iteration limit");
  EXPECT_GE(m["frames_paired"].as<int>(), 95);
  EXPECT_EQ(m["restarts"].as<int>(), 0) << controller.log();
  // It moved through several views. How far depends on how long view selection takes against the
  // robot's clock (the arm stands while a step runs), so the bounds leave room for a loaded
  // machine and for the sanitizers (docs/results.md).
  EXPECT_GE(m["view_targets"].as<int>(), VANTAGE_SANITIZED ? 3 : 8);
  EXPECT_GT(m["distance_traveled_m"].as<double>(), VANTAGE_SANITIZED ? 0.02 : 0.12);
  EXPECT_NE(sim.log().find(" 0 refused"), std::string::npos) << sim.log();
}

}  // namespace
}  // namespace vantage
