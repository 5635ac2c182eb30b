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

  // vantage_controller only.
  // Time is the clock topic's (a simulator's, ROS's use_sim_time); false: the system clock, and
  // stamps are ROS time (seconds since the epoch).
  bool use_sim_time = false;
  // The watchdog holds the robot when no depth frame or no robot state arrived for this long
  // (wall-clock s: a simulator's clock stops with it) ...
  double stale_timeout_s = 0.5;
  // ... or when execution sent no command for this long (wall-clock s: a stalled component).
  double stall_timeout_s = 2.0;
  // How long to wait for the robot's first state at the start (wall-clock s).
  double connect_timeout_s = 10.0;
  // Depth frames between two robot states farther apart than this (s) are not paired.
  double max_state_gap_s = 0.5;
  // RViz-style viewer topics: the map mesh (visualization_msgs/Marker) and the camera path
  // (nav_msgs/Path), published at most this often (Hz); 0: not at all.
  std::string marker_topic = "vantage/map_marker";
  std::string path_topic = "vantage/camera_path";
  double viewer_rate_hz = 1.0;

  // Reads the keys of a `robot_io:` mapping (absent keys keep their defaults) and rejects
  // unknown keys. Throws ConfigError (one line, naming file, line and key) on a bad value.
  void read(YamlReader& reader);
};

// "rt/" + name: the DDS topic of a ROS 2 topic name.
std::string dds_topic_name(const std::string& ros_name);

}  // namespace vantage::robot_io
