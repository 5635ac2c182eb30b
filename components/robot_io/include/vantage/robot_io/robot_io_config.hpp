// The `robot_io.*` block of a run config: how vantage_controller and `vantage sim_robot` reach
// each other (or a ROS 2 robot driver) over DDS. Topic names are ROS 2 names without the leading
// slash; on the wire they carry ROS 2's "rt/" prefix (docs/robot_io.md).
#pragma once

#include <string>

#include "vantage/common/yaml_reader.hpp"

namespace vantage::robot_io {

struct RobotIoConfig {
  int domain_id = 0;                                           // DDS domain, 0 .. 232
  std::string depth_topic = "camera/depth/image_raw";          // sensor_msgs/Image
  std::string camera_info_topic = "camera/depth/camera_info";  // sensor_msgs/CameraInfo
  std::string pose_topic = "camera/pose";          // geometry_msgs/PoseStamped: free-flyer, T_W_B
  std::string joint_state_topic = "joint_states";  // sensor_msgs/JointState: arm
  std::string trajectory_topic = "vantage/trajectory";      // MultiDOF (free-flyer) / Joint (arm)
  std::string clock_topic = "clock";                        // rosgraph_msgs/Clock (sim time)
  std::string world_frame = "world";                        // frame of poses and trajectories
  std::string camera_frame = "camera_depth_optical_frame";  // frame of the depth images
  std::string body_joint = "camera_body";                   // the free-flyer trajectory's one joint
  // The robot stops by itself when no trajectory arrived for this long (s), as real drivers do.
  double command_timeout_s = 0.5;
  // A trajectory whose first point lies farther than this (meter-equivalents) from the robot's
  // state is refused.
  double start_tolerance_me = 0.05;

  // Reads the keys of a `robot_io:` mapping (absent keys keep their defaults) and rejects
  // unknown keys. Throws ConfigError (one line, naming file, line and key) on a bad value.
  void read(YamlReader& reader);
};

// "rt/" + name: the DDS topic of a ROS 2 topic name.
std::string dds_topic_name(const std::string& ros_name);

}  // namespace vantage::robot_io
