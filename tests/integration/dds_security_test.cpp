// DDS Security (config/dds/secure.xml with a profile from `vantage security init`) on loopback:
// the authorised pair (vantage sim_robot as sim_robot, vantage_controller as controller)
// completes the reduced SIMENV1 run while a participant without a certificate on the same domain
// neither reads the controller's trajectories nor gets a depth image accepted; a viewer reads
// telemetry and may neither read trajectories nor publish robot topics.
#include "vantage/robot_io/dds_security.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "sanitizers.hpp"
#include "vantage/robot_io/dds_io.hpp"
#include "vantage/robot_io/ros2_messages.hpp"

namespace vantage::robot_io {
namespace {

using testing::ChildProcess;
using testing::eventually;

const std::string kVantage = VANTAGE_BINARY;
const std::string kController = VANTAGE_CONTROLLER_BINARY;
const std::string kSource = VANTAGE_SOURCE_DIR;
const std::string kConfig = kSource + "/tests/integration/data/reduced_simenv1_robot.yaml";

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(DdsSecurityRoles, EachRoleMayDoWhatItsPartNeeds) {
  RobotIoConfig io;
  io.trajectory_topic = "arm/trajectory";
  const std::vector<SecurityRole> roles = security_roles(io);
  ASSERT_EQ(roles.size(), 3u);
  const SecurityRole& controller = roles[0];
  const SecurityRole& robot = roles[1];
  const SecurityRole& viewer = roles[2];
  EXPECT_EQ(controller.name, "controller");
  EXPECT_TRUE(contains(controller.publish, "rt/arm/trajectory"));
  EXPECT_TRUE(contains(controller.publish, "vantage/*"));
  EXPECT_TRUE(contains(controller.subscribe, "rt/camera/depth/image_raw"));
  EXPECT_FALSE(contains(controller.publish, "rt/camera/depth/image_raw"));
  EXPECT_TRUE(contains(robot.publish, "rt/camera/depth/image_raw"));
  EXPECT_TRUE(contains(robot.subscribe, "rt/arm/trajectory"));
  EXPECT_TRUE(viewer.publish.empty());
  EXPECT_TRUE(contains(viewer.subscribe, "vantage/*"));
  EXPECT_FALSE(contains(viewer.subscribe, "rt/arm/trajectory"));
}

class DdsSecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = 1 + static_cast<int>(::getpid() % 230);
    dir_ = std::filesystem::temp_directory_path() /
           ("vantage_dds_security_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::ostringstream out, err;
    ASSERT_EQ(security_init_command(dir_ / "profile", RobotIoConfig{}, out, err), 0) << err.str();
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  // This process's participants: the plain loopback profile, or the secure one as `identity`.
  void use_profile(const std::string& identity) const {
    const std::string profile = identity.empty() ? "loopback.xml" : "secure.xml";
    setenv("CYCLONEDDS_URI", ("file://" + kSource + "/config/dds/" + profile).c_str(), 1);
    setenv("VANTAGE_DDS_SECURITY_DIR", (dir_ / "profile").c_str(), 1);
    setenv("VANTAGE_DDS_IDENTITY", identity.c_str(), 1);
  }
  // A Vantage binary run with the secure profile as `identity`.
  bool start(ChildProcess& p, const std::string& identity, std::vector<std::string> args) const {
    std::vector<std::string> command = {
        "/usr/bin/env", "CYCLONEDDS_URI=file://" + kSource + "/config/dds/secure.xml",
        "VANTAGE_DDS_SECURITY_DIR=" + (dir_ / "profile").string(),
        "VANTAGE_DDS_IDENTITY=" + identity};
    command.insert(command.end(), args.begin(), args.end());
    return p.start(command, dir_ / (identity + ".log"));
  }
  std::string domain_set(const char* key = "robot_io.domain_id") const {
    return std::string(key) + "=" + std::to_string(domain_);
  }

  int domain_ = 0;
  std::filesystem::path dir_;
};

TEST_F(DdsSecurityTest, TheAuthorisedPairCompletesAndAStrangerIsLockedOut) {
  ChildProcess sim, controller;
  ASSERT_TRUE(
      start(sim, "sim_robot",
            {kVantage, "sim_robot", kConfig, "--speed",
             std::to_string(10.0 / vantage::testing::kSanitizerSlowdown), "--set", domain_set()}));
  ASSERT_TRUE(start(controller, "controller",
                    {kController, kConfig, "--quiet", "--out", (dir_ / "results").string(), "--set",
                     domain_set(), "--set", vantage::testing::stretched_stale_timeout_set()}));

  // The stranger: no certificate, on the same domain, listening for trajectories and sending
  // depth images the controller would reject (rgb8, one log line each) if any reached it.
  use_profile("");
  RobotIoParticipant stranger(domain_);
  const RobotIoConfig io;
  const dds_entity_t trajectories = stranger.make_reader(
      io.trajectory_topic, trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc,
      Delivery::kReliable, 8);
  const dds_entity_t images =
      stranger.make_writer(io.depth_topic, sensor_msgs_msg_dds__Image__desc, Delivery::kBestEffort);
  std::string encoding = "rgb8", frame = "camera_depth_optical_frame";
  std::vector<std::uint8_t> pixels(160 * 120 * 3, 7);
  RosImage image{};
  image.header.frame_id = frame.data();
  image.height = 120;
  image.width = 160;
  image.encoding = encoding.data();
  image.step = 160 * 3;
  image.data._buffer = pixels.data();
  image.data._length = image.data._maximum = static_cast<std::uint32_t>(pixels.size());
  std::size_t stolen = 0;
  const auto start = std::chrono::steady_clock::now();
  while (controller.running() &&
         std::chrono::steady_clock::now() - start <
             std::chrono::duration<double>(400.0 * vantage::testing::kSanitizerSlowdown)) {
    image.header.stamp = to_ros_time(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ASSERT_GE(dds_write(images, &image), 0);
    take_each<RosMultiDofTrajectory>(trajectories, [&](const RosMultiDofTrajectory&) { ++stolen; });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::optional<int> code = controller.wait(10.0);
  sim.signal(SIGINT);
  ASSERT_TRUE(code.has_value()) << "the controller did not finish: " << controller.log();
  ASSERT_EQ(*code, 0) << controller.log();
  const YAML::Node m = YAML::LoadFile((dir_ / "results/metrics.json").string());
  const std::string why = m["terminated_because"].as<std::string>();
  EXPECT_TRUE(why == "no frontier left" || why == "no frontier that can be planned to") << why;
  EXPECT_GE(m["frames_paired"].as<std::uint64_t>(), 500u);
  // Each image that decodes badly is one log line; the stranger's would say its encoding.
  EXPECT_EQ(controller.log().find("encoding 'rgb8'"), std::string::npos)
      << "a stranger's image reached the controller: " << controller.log();
  EXPECT_LE(m["images_rejected"].as<std::uint64_t>(), 1u) << "the first, before camera info";
  EXPECT_EQ(stolen, 0u) << "a stranger read the controller's trajectories";
  std::printf("secure pair: %s, %llu frames, %.1f s wall; the stranger read %zu trajectories\n",
              why.c_str(), static_cast<unsigned long long>(m["frames_paired"].as<std::uint64_t>()),
              m["runtime_wall_s"].as<double>(), stolen);
}

TEST_F(DdsSecurityTest, AViewerReadsTelemetryButNeitherTrajectoriesNorWritesRobotTopics) {
  // A run publishing telemetry as the controller; a viewer's `vantage telemetry` receives it.
  ChildProcess run, telemetry;
  ASSERT_TRUE(start(run, "controller",
                    {kVantage, "run", kSource + "/tests/controller/data/reduced_simenv1.yaml",
                     "--quiet", "--out", (dir_ / "run").string(), "--set", "telemetry.enabled=true",
                     "--set", domain_set("telemetry.domain_id"), "--set", "executor=threaded",
                     "--set", "timing.t_map_s=0.05", "--set", "limits.max_iterations=200"}));
  ASSERT_TRUE(start(telemetry, "viewer",
                    {kVantage, "telemetry", "--domain", std::to_string(domain_), "--topic",
                     "vantage/map_stats", "--count", "2", "--timeout", "60"}));
  const std::optional<int> received = telemetry.wait(90.0);
  ASSERT_TRUE(received.has_value()) << telemetry.log();
  EXPECT_EQ(*received, 0) << "the viewer got no telemetry: " << telemetry.log();

  // In this process, as the viewer: the trajectory topic and the robot's topics are refused.
  use_profile("viewer");
  RobotIoParticipant viewer(domain_);
  const RobotIoConfig io;
  EXPECT_THROW((void)viewer.make_reader(io.trajectory_topic,
                                        trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc,
                                        Delivery::kReliable),
               std::runtime_error);
  EXPECT_THROW((void)viewer.make_writer(io.depth_topic, sensor_msgs_msg_dds__Image__desc,
                                        Delivery::kBestEffort),
               std::runtime_error);
  EXPECT_THROW((void)viewer.make_writer(io.trajectory_topic,
                                        trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc,
                                        Delivery::kReliable),
               std::runtime_error);
  run.signal(SIGINT);
  (void)run.wait(30.0);
}

TEST_F(DdsSecurityTest, WithoutTheIdentityTheSecureProfileIsAOneLineError) {
  setenv("CYCLONEDDS_URI", ("file://" + kSource + "/config/dds/secure.xml").c_str(), 1);
  unsetenv("VANTAGE_DDS_IDENTITY");
  setenv("VANTAGE_DDS_SECURITY_DIR", (dir_ / "profile").c_str(), 1);
  try {
    RobotIoParticipant p(domain_);
    FAIL() << "a participant started without an identity";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("robot io: cannot start DDS"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace vantage::robot_io
