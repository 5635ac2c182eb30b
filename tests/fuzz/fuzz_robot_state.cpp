// Fuzz target: what vantage_controller takes as the robot's state and clock: the first byte
// picks the topic (0: rosgraph_msgs/Clock, 1: a free-flyer's PoseStamped, 2: an arm's
// JointState), the rest is the XCDR1 payload, decoded as robot_input does. Contract: a finite
// stamp >= 0 and a finite pose with an orthonormal rotation, or finite positions of every
// configured joint; else a one-line rejection.
#include <cmath>

#include "fuzz_dds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  using namespace vantage::robot_io;
  fuzz::InputSplitter in(data, size);
  const std::uint8_t topic = in.take_byte() % 3;
  double stamp_s = -1.0;
  std::string error;
  if (topic == 0) {
    const Received<RosClock> msg(in.take_rest(), rosgraph_msgs_msg_dds__Clock__desc);
    if (!msg.valid()) return 0;
    error = decode_time(msg->clock, stamp_s);
  } else if (topic == 1) {
    const Received<RosPoseStamped> msg(in.take_rest(), geometry_msgs_msg_dds__PoseStamped__desc);
    if (!msg.valid()) return 0;
    Isometry3 T_W_B = Isometry3::Identity();
    error = decode_time(msg->header.stamp, stamp_s);
    if (error.empty()) error = decode_pose(msg->pose, T_W_B);
    if (error.empty()) {
      const Eigen::Matrix3d R = T_W_B.linear();
      if (!T_W_B.matrix().allFinite() ||
          !(R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6))
        fuzz::violated("robot state: accepted a pose that is not a rigid transform");
    }
  } else {
    const Received<RosJointState> msg(in.take_rest(), sensor_msgs_msg_dds__JointState__desc);
    if (!msg.valid()) return 0;
    std::vector<double> positions;
    error = decode_joint_state(*msg, fuzz::kJointNames, stamp_s, positions);
    if (error.empty()) {
      if (positions.size() != fuzz::kJointNames.size())
        fuzz::violated("robot state: positions do not match the joints");
      for (const double q : positions)
        if (!std::isfinite(q)) fuzz::violated("robot state: a non-finite position was kept");
    }
  }
  fuzz::check_decode(error, "robot state");
  if (error.empty() && !(std::isfinite(stamp_s) && stamp_s >= 0.0))
    fuzz::violated("robot state: accepted a bad stamp");
  return 0;
}
