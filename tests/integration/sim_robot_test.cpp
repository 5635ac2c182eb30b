// `vantage sim_robot` in its own process, driven from this one over DDS (loopback profile) as
// vantage_controller or a ROS 2 node would: its depth images decode with the config's camera,
// its pose follows the trajectories sent, it stops by itself when they stop coming, and it
// refuses a trajectory that starts away from the robot.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/controller/run_config.hpp"
#include "vantage/robot_io/dds_io.hpp"
#include "vantage/robot_io/ros2_messages.hpp"

namespace vantage {
namespace {

using Clock = std::chrono::steady_clock;
using robot_io::Delivery;
using robot_io::PoseWaypoint;

const std::string kBinary = VANTAGE_BINARY;
const std::string kConfig =
    std::string(VANTAGE_SOURCE_DIR) + "/tests/controller/data/reduced_simenv1.yaml";
const std::string kArmConfigPath =
    std::string(VANTAGE_SOURCE_DIR) + "/tests/controller/data/reduced_simenv1_arm.yaml";
const char* const kArmConfig = kArmConfigPath.c_str();
constexpr double kSpeed = 5.0;            // sim seconds per wall second
constexpr double kCommandTimeoutS = 1.0;  // sim seconds

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// `vantage sim_robot` in a process of its own, its output to a log file.
class SimRobotTest : public ::testing::Test {
 protected:
  virtual const char* config_file() const { return kConfig.c_str(); }
  void SetUp() override {
    setenv("CYCLONEDDS_URI",
           ("file://" + std::string(VANTAGE_SOURCE_DIR) + "/config/dds/loopback.xml").c_str(), 1);
    domain_ = 1 + static_cast<int>(::getpid() % 200);
    log_ = std::filesystem::temp_directory_path() /
           ("vantage_sim_robot_" + std::to_string(::getpid()) + ".log");
    std::vector<std::string> args = {
        kBinary,
        "sim_robot",
        config_file(),
        "--speed",
        std::to_string(kSpeed),
        "--duration",
        "150",
        "--set",
        "robot_io.domain_id=" + std::to_string(domain_),
        "--set",
        "robot_io.command_timeout_s=" + std::to_string(kCommandTimeoutS)};
    ASSERT_TRUE(process_.start(args, log_));
  }
  void TearDown() override {
    stop();
    std::filesystem::remove(log_);
  }
  // SIGTERM: the robot stops and prints its summary. Returns its exit code.
  int stop() {
    process_.signal(SIGTERM);
    return process_.wait(60.0).value_or(-1);
  }
  bool running() { return process_.running(); }
  // Calls poll() every 20 ms until done(), timeout_s or the process ended; returns done().
  template <class Poll, class Done>
  bool poll_until(Poll&& poll, Done&& done, double timeout_s) {
    const auto start = Clock::now();
    while (!done() && seconds_since(start) < timeout_s && running()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      poll();
    }
    return done();
  }
  std::string log() const { return process_.log(); }

  int domain_ = 0;
  std::filesystem::path log_;
  testing::ChildProcess process_;
};

TEST_F(SimRobotTest, ServesTheCameraAndFollowsTrajectoriesUntilTheyStop) {
  const controller::RunConfig config = controller::load_run_config(kConfig);
  const robot_io::RobotIoConfig& io = config.robot_io;
  robot_io::RobotIoParticipant dds(domain_);
  const dds_entity_t depth =
      dds.make_reader(io.depth_topic, sensor_msgs_msg_dds__Image__desc, Delivery::kBestEffort, 1);
  const dds_entity_t info = dds.make_reader(
      io.camera_info_topic, sensor_msgs_msg_dds__CameraInfo__desc, Delivery::kBestEffort, 1);
  const dds_entity_t pose = dds.make_reader(io.pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
                                            Delivery::kBestEffort, 1);
  const dds_entity_t clock =
      dds.make_reader(io.clock_topic, rosgraph_msgs_msg_dds__Clock__desc, Delivery::kBestEffort, 1);
  const dds_entity_t trajectory =
      dds.make_writer(io.trajectory_topic, trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc,
                      Delivery::kReliable);

  // The robot's newest pose and sim time.
  Isometry3 T_W_B = Isometry3::Identity();
  double pose_stamp_s = -1.0, sim_time_s = -1.0;
  auto poll = [&] {
    robot_io::take_newest<robot_io::RosPoseStamped>(pose, [&](const robot_io::RosPoseStamped& m) {
      ASSERT_EQ(robot_io::decode_pose(m.pose, T_W_B), "");
      ASSERT_EQ(robot_io::decode_time(m.header.stamp, pose_stamp_s), "");
      EXPECT_STREQ(m.header.frame_id, "world");
    });
    robot_io::take_newest<robot_io::RosClock>(clock, [&](const robot_io::RosClock& m) {
      double t = 0.0;
      ASSERT_EQ(robot_io::decode_time(m.clock, t), "");
      EXPECT_GE(t, sim_time_s);  // the clock never runs backwards
      sim_time_s = t;
    });
  };
  auto wait_until = [&](auto&& done, double timeout_s) {
    return poll_until(poll, done, timeout_s);
  };
  ASSERT_TRUE(wait_until([&] { return pose_stamp_s >= 0.0 && sim_time_s >= 0.0; }, 15.0)) << log();

  // The depth image and its camera info decode with the config's camera.
  bool decoded = false;
  ASSERT_TRUE(wait_until(
      [&] {
        robot_io::take_newest<robot_io::RosCameraInfo>(info, [&](const robot_io::RosCameraInfo& i) {
          robot_io::take_newest<robot_io::RosImage>(depth, [&](const robot_io::RosImage& im) {
            DepthFrame frame;
            EXPECT_EQ(robot_io::decode_depth_image(im, i, config.camera, frame), "");
            std::size_t readings = 0;
            for (float z : frame.depth_m) readings += z > 0.0f;
            EXPECT_GT(readings, frame.depth_m.size() / 2);
            decoded = true;
          });
        });
        return decoded;
      },
      10.0));
  const Vec3 start = T_W_B.translation();

  // A trajectory 0.3 m along x over 3 s of sim time, resent every 50 ms (as a controller keeps
  // its command alive): the robot gets there.
  auto trajectory_to = [&](const Vec3& goal, double duration_s) {
    const Isometry3 from = T_W_B;
    Isometry3 to = from;
    to.translation() = goal;
    return std::vector<PoseWaypoint>{{0.0, from}, {duration_s, to}};
  };
  robot_io::MultiDofTrajectoryWriter writer;
  robot_io::RosMultiDofTrajectory msg;
  const std::vector<PoseWaypoint> first = trajectory_to(start + Vec3(0.3, 0, 0), 3.0);
  const double first_stamp_s = sim_time_s;
  ASSERT_TRUE(wait_until(
      [&] {
        writer.fill(first_stamp_s, io.world_frame, io.body_joint, first, msg);
        (void)dds_write(trajectory, &msg);
        return (T_W_B.translation() - (start + Vec3(0.3, 0, 0))).norm() < 1e-6;
      },
      10.0))
      << log();

  // Sent once: the robot moves for command_timeout_s after it received the trajectory (0.1 m at
  // 0.1 m/s), then stops by itself and says when. Waits are on the poses' stamps, not on the
  // clock: the newest pose taken may be older than the newest clock on a loaded machine, and the
  // trajectory may arrive a while after it was sent.
  const Vec3 second_start = T_W_B.translation();
  poll();
  writer.fill(sim_time_s, io.world_frame, io.body_joint,
              trajectory_to(second_start + Vec3(-0.5, 0, 0), 5.0), msg);
  (void)dds_write(trajectory, &msg);
  const double sent_s = sim_time_s;
  double stop_s = -1.0;
  const std::string stop_line = "no command for ";
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string out = log();
        const std::size_t at = out.find(stop_line);
        if (at == std::string::npos) return false;
        const std::size_t t_at = out.find("at t = ", at);
        if (t_at == std::string::npos || out.find(" s: stopped", t_at) == std::string::npos)
          return false;
        stop_s = std::stod(out.substr(t_at + 7));
        return true;
      },
      30.0))
      << log();
  ASSERT_TRUE(wait_until([&] { return pose_stamp_s > stop_s; }, 10.0)) << log();
  const double moved_m = (T_W_B.translation() - second_start).norm();
  EXPECT_GT(stop_s - sent_s, kCommandTimeoutS - 1e-9);
  EXPECT_GT(moved_m, 0.05) << log();
  EXPECT_LT(moved_m, 0.1 * (stop_s - sent_s) + 0.02) << log();
  const Vec3 stopped = T_W_B.translation();
  const double stopped_at_s = pose_stamp_s;
  ASSERT_TRUE(wait_until([&] { return pose_stamp_s > stopped_at_s + 1.0; }, 10.0));
  EXPECT_TRUE(T_W_B.translation().isApprox(stopped, 1e-12)) << "moved while stopped";

  // A trajectory that starts 1 m from the robot is refused: it stays where it is.
  Isometry3 away = T_W_B;
  away.translation() += Vec3(0, 1.0, 0);
  Isometry3 away_goal = away;
  away_goal.translation() += Vec3(0.1, 0, 0);
  writer.fill(sim_time_s, io.world_frame, io.body_joint, {{0.0, away}, {1.0, away_goal}}, msg);
  (void)dds_write(trajectory, &msg);
  const double refused_at_s = sim_time_s;
  ASSERT_TRUE(wait_until([&] { return pose_stamp_s > refused_at_s + 1.0; }, 10.0));
  EXPECT_TRUE(T_W_B.translation().isApprox(stopped, 1e-12));

  EXPECT_EQ(stop(), 0);
  const std::string out = log();
  EXPECT_NE(out.find("no command for"), std::string::npos) << out;
  EXPECT_NE(out.find("refused at t = "), std::string::npos) << out;
  EXPECT_NE(out.find("from the robot (robot_io.start_tolerance_me"), std::string::npos) << out;
  EXPECT_NE(out.find("1 refused, 1 command time-outs"), std::string::npos) << out;
}

// The WAM of the reduced arm config: its joint states come out under the URDF's joint names, and
// a joint trajectory moves it through its Simbody plant.
class SimRobotArmTest : public SimRobotTest {
 protected:
  const char* config_file() const override { return kArmConfig; }
};

TEST_F(SimRobotArmTest, PublishesJointStatesAndFollowsJointTrajectories) {
  const controller::RunConfig config = controller::load_run_config(kArmConfig);
  const robot_io::RobotIoConfig& io = config.robot_io;
  robot_io::RobotIoParticipant dds(domain_);
  const dds_entity_t state = dds.make_reader(
      io.joint_state_topic, sensor_msgs_msg_dds__JointState__desc, Delivery::kBestEffort, 1);
  const dds_entity_t trajectory = dds.make_writer(
      io.trajectory_topic, trajectory_msgs_msg_dds__JointTrajectory__desc, Delivery::kReliable);
  const std::vector<std::string> names = {"wam_j1", "wam_j2", "wam_j3", "wam_j4",
                                          "wam_j5", "wam_j6", "wam_j7"};
  std::vector<double> q;
  double stamp_s = -1.0;
  auto poll = [&] {
    robot_io::take_newest<robot_io::RosJointState>(state, [&](const robot_io::RosJointState& m) {
      ASSERT_EQ(robot_io::decode_joint_state(m, names, stamp_s, q), "");
    });
  };
  auto wait_until = [&](auto&& done, double timeout_s) {
    return poll_until(poll, done, timeout_s);
  };
  ASSERT_TRUE(wait_until([&] { return stamp_s >= 0.0; }, 20.0)) << log();
  const std::vector<double> start = {1.5708, -0.3, 0.0, 1.8, 0.0, 0.8, 0.0};
  for (std::size_t j = 0; j < start.size(); ++j) EXPECT_NEAR(q[j], start[j], 1e-3) << j;

  // Joint 1 by 0.2 rad over 2 s of sim time, resent: the plant follows it there.
  std::vector<double> goal = start;
  goal[0] += 0.2;
  const double sent_s = stamp_s;
  robot_io::JointTrajectoryWriter writer;
  robot_io::RosJointTrajectory msg;
  const std::vector<robot_io::JointWaypoint> path = {{0.0, start}, {2.0, goal}};
  EXPECT_TRUE(wait_until(
      [&] {
        writer.fill(sent_s, names, path, msg);
        (void)dds_write(trajectory, &msg);
        return stamp_s > sent_s + 3.0 && std::abs(q[0] - goal[0]) < 0.01;
      },
      15.0))
      << "joint 1 at " << (q.empty() ? 0.0 : q[0]) << "\n"
      << log();
  for (std::size_t j = 1; j < start.size(); ++j) EXPECT_NEAR(q[j], start[j], 0.01) << j;
}

}  // namespace
}  // namespace vantage
