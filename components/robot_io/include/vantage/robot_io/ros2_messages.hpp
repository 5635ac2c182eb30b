// ROS 2 messages (components/robot_io/ros2_msgs.idl, compiled by idlc) to and from Vantage's
// types: the robot I/O layer of vantage_controller and `vantage sim_robot` (docs/robot_io.md).
//
// Outgoing messages are filled by writer objects that own the buffers the messages point into
// (idlc's C types hold raw pointers), so a message stays valid until the writer's next fill.
// Incoming messages are checked before use: a decode returns an empty string when the message
// was taken, else one line saying what was wrong and what was expected; `out` is then unchanged.
//
// Frames: poses are T_W_X (X's frame -> world frame W, the map's frame), in metres; stamps are
// the run's clock (ROS time: sim time or wall time), in seconds.
// Thread safety: the functions are reentrant; a writer object is used by one thread at a time.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ros2_msgs.h"
#include "vantage/common/camera.hpp"
#include "vantage/common/geometry.hpp"

namespace vantage::robot_io {

using RosTime = builtin_interfaces_msg_dds__Time_;
using RosDuration = builtin_interfaces_msg_dds__Duration_;
using RosClock = rosgraph_msgs_msg_dds__Clock_;
using RosImage = sensor_msgs_msg_dds__Image_;
using RosCameraInfo = sensor_msgs_msg_dds__CameraInfo_;
using RosJointState = sensor_msgs_msg_dds__JointState_;
using RosPose = geometry_msgs_msg_dds__Pose_;
using RosPoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using RosMultiDofTrajectory = trajectory_msgs_msg_dds__MultiDOFJointTrajectory_;
using RosJointTrajectory = trajectory_msgs_msg_dds__JointTrajectory_;

// Seconds (finite, >= 0, below 2^31) to ROS time; throws std::invalid_argument otherwise.
RosTime to_ros_time(double stamp_s);
RosDuration to_ros_duration(double duration_s);
// ROS time to seconds; "" when valid (nanosec < 1e9, sec >= 0), else the reason.
std::string decode_time(const RosTime& t, double& stamp_s);
double to_seconds(const RosDuration& d);

// A pose to ROS (unit quaternion) and back: the decode rejects non-finite values and
// quaternions whose norm is off 1 by more than 1e-3 (others are normalized).
RosPose to_ros_pose(const Isometry3& T_W_X);
std::string decode_pose(const RosPose& pose, Isometry3& T_W_X);

// Depth images as REP 118 has them: encoding "32FC1", metres, no reading = NaN (what
// DepthImageWriter sends); decode_depth_image also takes "16UC1" (millimetres, no reading = 0)
// and big-endian data. Vantage's frames hold 0 where there is no reading.
class DepthImageWriter {
 public:
  // Fills `image` and `info` from `frame` (depth, intrinsics, stamp); they point into this
  // writer until the next call. Throws std::invalid_argument for a frame whose depth does not
  // match its intrinsics.
  void fill(const DepthFrame& frame, std::string_view frame_id, RosImage& image,
            RosCameraInfo& info);

 private:
  std::string frame_id_;
  std::string encoding_ = "32FC1";
  std::string distortion_model_ = "plumb_bob";
  std::vector<std::uint8_t> data_;
  std::vector<double> distortion_;
};

// Decodes an image and its camera info into out.depth_m, out.intrinsics and out.stamp_s (the
// image's stamp). The camera must be `expected` (size, and fx, fy, cx, cy within 1e-6 relative);
// its range limits are kept. Rejects: another encoding, a size that disagrees between image,
// camera info and `expected`, a step or data length that does not hold the image, a K that is
// not finite, negative or zero finite depths (NaN and +-Inf are no reading, as in REP 118).
std::string decode_depth_image(const RosImage& image, const RosCameraInfo& info,
                               const CameraIntrinsics& expected, DepthFrame& out);

// One waypoint of a trajectory: where the robot is to be, time_s after the trajectory's start.
struct PoseWaypoint {
  double time_s = 0.0;
  Isometry3 T_W_B = Isometry3::Identity();  // the robot's body (free-flyer: the camera body)
};
struct JointWaypoint {
  double time_s = 0.0;
  std::vector<double> positions;  // rad or m, in the order of the joint names
};

// A free-flyer's trajectory as a MultiDOFJointTrajectory of one joint (`joint_name`, the
// body's pose in the header's frame). The message points into the writer until its next fill.
class MultiDofTrajectoryWriter {
 public:
  void fill(double stamp_s, std::string_view frame_id, std::string_view joint_name,
            const std::vector<PoseWaypoint>& waypoints, RosMultiDofTrajectory& out);

 private:
  std::string frame_id_, joint_name_;
  char* joint_name_ptr_ = nullptr;
  std::vector<trajectory_msgs_msg_dds__MultiDOFJointTrajectoryPoint_> points_;
  std::vector<geometry_msgs_msg_dds__Transform_> transforms_;
};
// Rejects: no point, more than one joint, a point without exactly one transform, times that are
// negative, not finite or not increasing, a transform that decode_pose rejects.
std::string decode_multidof_trajectory(const RosMultiDofTrajectory& msg,
                                       std::vector<PoseWaypoint>& out);

// An arm's trajectory: positions of `joint_names` per point.
class JointTrajectoryWriter {
 public:
  void fill(double stamp_s, const std::vector<std::string>& joint_names,
            const std::vector<JointWaypoint>& waypoints, RosJointTrajectory& out);

 private:
  std::string frame_id_;
  std::vector<std::string> names_;
  std::vector<char*> name_ptrs_;
  std::vector<trajectory_msgs_msg_dds__JointTrajectoryPoint_> points_;
};
// Positions in the order of `joint_names` (the message may list the joints in any order and
// more of them). Rejects: a missing joint, a point whose positions do not match the joint names,
// times not finite or not increasing, positions not finite.
std::string decode_joint_trajectory(const RosJointTrajectory& msg,
                                    const std::vector<std::string>& joint_names,
                                    std::vector<JointWaypoint>& out);

// An arm's state: positions of `joint_names` (no velocity or effort). The message points into the
// writer until its next fill.
class JointStateWriter {
 public:
  void fill(double stamp_s, const std::vector<std::string>& joint_names,
            const std::vector<double>& positions, RosJointState& out);

 private:
  std::string frame_id_;
  std::vector<std::string> names_;
  std::vector<char*> name_ptrs_;
  std::vector<double> positions_;
};

// Joint positions in the order of `joint_names` from a JointState (names in any order, extra
// joints ignored); rejects a missing joint, a length mismatch, a non-finite position.
std::string decode_joint_state(const RosJointState& msg,
                               const std::vector<std::string>& joint_names, double& stamp_s,
                               std::vector<double>& positions);

}  // namespace vantage::robot_io
