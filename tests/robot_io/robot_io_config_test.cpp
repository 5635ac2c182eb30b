#include "vantage/robot_io/robot_io_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "config_block.hpp"

namespace vantage::robot_io {
namespace {

RobotIoConfig read_config(const std::string& yaml) {
  return vantage::testing::read_block<RobotIoConfig>(yaml, "robot_io");
}

TEST(RobotIoConfig, DefaultsStandWhenKeysAreAbsent) {
  const RobotIoConfig c = read_config("robot_io: {}\n");
  EXPECT_EQ(c.domain_id, 0);
  EXPECT_EQ(c.depth_topic, "camera/depth/image_raw");
  EXPECT_EQ(c.trajectory_topic, "vantage/trajectory");
  EXPECT_EQ(c.command_timeout_s, 0.5);
  EXPECT_EQ(c.start_tolerance_me, 0.05);
  EXPECT_EQ(dds_topic_name(c.clock_topic), "rt/clock");
}

TEST(RobotIoConfig, ReadsEveryKey) {
  const RobotIoConfig c = read_config(
      "robot_io:\n"
      "  domain_id: 42\n"
      "  depth_topic: wrist/depth/image_rect_raw\n"
      "  camera_info_topic: wrist/depth/camera_info\n"
      "  pose_topic: wrist/pose\n"
      "  joint_state_topic: wam/joint_states\n"
      "  trajectory_topic: wam/trajectory\n"
      "  clock_topic: sim/clock\n"
      "  world_frame: map\n"
      "  camera_frame: wrist_depth_optical\n"
      "  body_joint: wrist\n"
      "  command_timeout_s: 0.25\n"
      "  start_tolerance_me: 0.1\n"
      "  use_sim_time: true\n"
      "  stale_timeout_s: 0.3\n"
      "  stall_timeout_s: 4\n"
      "  connect_timeout_s: 20\n"
      "  max_state_gap_s: 0.2\n");
  EXPECT_EQ(c.domain_id, 42);
  EXPECT_EQ(c.depth_topic, "wrist/depth/image_rect_raw");
  EXPECT_EQ(c.camera_info_topic, "wrist/depth/camera_info");
  EXPECT_EQ(c.pose_topic, "wrist/pose");
  EXPECT_EQ(c.joint_state_topic, "wam/joint_states");
  EXPECT_EQ(c.trajectory_topic, "wam/trajectory");
  EXPECT_EQ(c.clock_topic, "sim/clock");
  EXPECT_EQ(c.world_frame, "map");
  EXPECT_EQ(c.camera_frame, "wrist_depth_optical");
  EXPECT_EQ(c.body_joint, "wrist");
  EXPECT_EQ(c.command_timeout_s, 0.25);
  EXPECT_EQ(c.start_tolerance_me, 0.1);
  EXPECT_TRUE(c.use_sim_time);
  EXPECT_EQ(c.stale_timeout_s, 0.3);
  EXPECT_EQ(c.stall_timeout_s, 4.0);
  EXPECT_EQ(c.connect_timeout_s, 20.0);
  EXPECT_EQ(c.max_state_gap_s, 0.2);
}

void expect_error(const std::string& yaml, const std::string& key) {
  vantage::testing::expect_block_error<RobotIoConfig>(yaml, "robot_io", key);
}

TEST(RobotIoConfig, RejectsUnknownKeysBadTopicsAndOutOfRangeValues) {
  expect_error("robot_io:\n  depth: x\n", "robot_io.depth");
  expect_error("robot_io:\n  domain_id: 233\n", "robot_io.domain_id");
  expect_error("robot_io:\n  depth_topic: /camera/depth\n", "robot_io.depth_topic");
  expect_error("robot_io:\n  pose_topic: camera//pose\n", "robot_io.pose_topic");
  expect_error("robot_io:\n  clock_topic: 'my clock'\n", "robot_io.clock_topic");
  expect_error("robot_io:\n  trajectory_topic: 9lives\n", "robot_io.trajectory_topic");
  expect_error("robot_io:\n  world_frame: ''\n", "robot_io.world_frame");
  expect_error("robot_io:\n  command_timeout_s: 0\n", "robot_io.command_timeout_s");
  expect_error("robot_io:\n  start_tolerance_me: -1\n", "robot_io.start_tolerance_me");
  expect_error("robot_io:\n  use_sim_time: maybe\n", "robot_io.use_sim_time");
  expect_error("robot_io:\n  stale_timeout_s: 0\n", "robot_io.stale_timeout_s");
  expect_error("robot_io:\n  stall_timeout_s: 1000\n", "robot_io.stall_timeout_s");
  expect_error("robot_io:\n  connect_timeout_s: 0\n", "robot_io.connect_timeout_s");
  expect_error("robot_io:\n  max_state_gap_s: -1\n", "robot_io.max_state_gap_s");
}

}  // namespace
}  // namespace vantage::robot_io
