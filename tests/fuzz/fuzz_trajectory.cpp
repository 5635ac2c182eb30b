// Fuzz target: a trajectory as `vantage sim_robot` (or a robot driver) receives it: the first
// byte picks the type (0: an arm's JointTrajectory, 1: a free-flyer's MultiDOFJointTrajectory),
// the rest is the XCDR1 payload, decoded as sim_robot does. Contract: waypoints at finite,
// increasing times with finite positions of every configured joint (or rigid poses), or a
// one-line rejection.
#include <cmath>

#include "fuzz_dds.hpp"

namespace {

template <class Waypoint>
void check_times(const std::vector<Waypoint>& waypoints) {
  if (waypoints.empty()) vantage::fuzz::violated("trajectory: accepted without waypoints");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!std::isfinite(waypoints[i].time_s) ||
        (i > 0 && !(waypoints[i].time_s > waypoints[i - 1].time_s)))
      vantage::fuzz::violated("trajectory: accepted times that are not finite and increasing");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  using namespace vantage::robot_io;
  fuzz::InputSplitter in(data, size);
  const bool joint = in.take_byte() % 2 == 0;
  std::string error;
  double stamp_s = 0.0;
  if (joint) {
    const Received<RosJointTrajectory> msg(in.take_rest(),
                                           trajectory_msgs_msg_dds__JointTrajectory__desc);
    if (!msg.valid()) return 0;
    std::vector<JointWaypoint> waypoints;
    error = decode_joint_trajectory(*msg, fuzz::kJointNames, waypoints);
    if (error.empty()) error = decode_time(msg->header.stamp, stamp_s);
    if (error.empty()) {
      check_times(waypoints);
      for (const JointWaypoint& w : waypoints) {
        if (w.positions.size() != fuzz::kJointNames.size())
          fuzz::violated("trajectory: positions do not match the joints");
        for (const double q : w.positions)
          if (!std::isfinite(q)) fuzz::violated("trajectory: a non-finite position was kept");
      }
    }
  } else {
    const Received<RosMultiDofTrajectory> msg(
        in.take_rest(), trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc);
    if (!msg.valid()) return 0;
    std::vector<PoseWaypoint> waypoints;
    error = decode_multidof_trajectory(*msg, waypoints);
    if (error.empty()) error = decode_time(msg->header.stamp, stamp_s);
    if (error.empty()) {
      check_times(waypoints);
      for (const PoseWaypoint& w : waypoints)
        if (!w.T_W_B.matrix().allFinite()) fuzz::violated("trajectory: accepted a non-finite pose");
    }
  }
  fuzz::check_decode(error, "trajectory");
  return 0;
}
