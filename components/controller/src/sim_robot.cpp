#include "vantage/controller/sim_robot.hpp"

#include <chrono>
#include <csignal>
#include <stdexcept>
#include <thread>
#include <vector>

#include "robot_setup.hpp"
#include "vantage/robot/free_flyer.hpp"
#include "vantage/robot_io/dds_io.hpp"
#include "vantage/robot_io/ros2_messages.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::controller {

namespace {

using robot_io::PoseWaypoint;

// The trajectory being followed: waypoints at absolute sim times.
struct FollowedTrajectory {
  std::vector<double> time_s;
  std::vector<robot::Configuration> q;
  bool empty() const { return q.empty(); }
  void clear() {
    time_s.clear();
    q.clear();
  }
  // Where the robot is at sim time t: the interpolation between the waypoints around t; before
  // the first waypoint, `current`; after the last, the last (and the trajectory is done).
  robot::Configuration at(const robot::RobotModel& model, double t,
                          const robot::Configuration& current, bool& done) const {
    done = t >= time_s.back();
    if (t < time_s.front()) return current;
    if (done) return q.back();
    std::size_t i = 1;
    while (time_s[i] < t) ++i;
    const double s = (t - time_s[i - 1]) / (time_s[i] - time_s[i - 1]);
    return model.interpolate(q[i - 1], q[i], s);
  }
};

}  // namespace

SimRobotStats run_sim_robot(const RunConfig& config, const SimRobotOptions& options,
                            std::ostream& log, const std::atomic<bool>* stop) {
  if (!(options.speed > 0.0)) throw std::invalid_argument("sim_robot: --speed: expected > 0");
  if (!(options.duration_s >= 0.0))
    throw std::invalid_argument("sim_robot: --duration: expected seconds >= 0");
  const sim::Scene scene = sim::load_scene(config.scene);
  const detail::RobotSetup setup = detail::make_robot(config, scene);
  if (setup.arm)
    throw std::runtime_error(
        "sim_robot: robot: arm is not served over DDS yet (expected robot: free_flyer)");
  const robot::RobotModel& model = *setup.model;
  const sim::DepthCamera camera(scene, config.camera, config.noise);
  const robot_io::RobotIoConfig& io = config.robot_io;

  robot_io::RobotIoParticipant dds(io.domain_id);
  using robot_io::Delivery;
  const dds_entity_t depth_writer =
      dds.make_writer(io.depth_topic, sensor_msgs_msg_dds__Image__desc, Delivery::kBestEffort);
  const dds_entity_t info_writer = dds.make_writer(
      io.camera_info_topic, sensor_msgs_msg_dds__CameraInfo__desc, Delivery::kBestEffort);
  const dds_entity_t pose_writer = dds.make_writer(
      io.pose_topic, geometry_msgs_msg_dds__PoseStamped__desc, Delivery::kBestEffort);
  const dds_entity_t clock_writer =
      dds.make_writer(io.clock_topic, rosgraph_msgs_msg_dds__Clock__desc, Delivery::kBestEffort);
  const dds_entity_t trajectory_reader =
      dds.make_reader(io.trajectory_topic, trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc,
                      Delivery::kReliable);

  SimRobotStats stats;
  robot::Configuration q = setup.start;
  FollowedTrajectory followed;
  double last_command_s = 0.0;
  robot_io::DepthImageWriter image_writer;
  robot_io::RosImage image;
  robot_io::RosCameraInfo info;
  DepthFrame frame;
  std::vector<PoseWaypoint> waypoints;
  const double period_s = config.timing.t_map_s;
  const auto wall_start = std::chrono::steady_clock::now();

  for (double t = 0.0; options.duration_s == 0.0 || t <= options.duration_s + 1e-9; t += period_s) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) break;
    stats.sim_time_s = t;

    // Commands: the newest trajectory, checked.
    robot_io::take_newest<robot_io::RosMultiDofTrajectory>(
        trajectory_reader, [&](const robot_io::RosMultiDofTrajectory& msg) {
          std::string error = robot_io::decode_multidof_trajectory(msg, waypoints);
          double stamp_s = 0.0;
          if (error.empty()) error = robot_io::decode_time(msg.header.stamp, stamp_s);
          if (error.empty() && (msg.joint_names._length != 1 ||
                                std::string_view(msg.joint_names._buffer[0]) != io.body_joint))
            error = "trajectory: joint is not '" + io.body_joint + "'";
          FollowedTrajectory candidate;
          if (error.empty()) {
            for (const PoseWaypoint& w : waypoints) {
              candidate.time_s.push_back(stamp_s + w.time_s);
              candidate.q.push_back(robot::FreeFlyer::configuration_from_pose(w.T_W_B));
            }
            // A trajectory replaces the one being followed from now on (a controller resends
            // it to keep it alive): the robot must be where it says the robot is now.
            bool done = false;
            const double off_me =
                model.distance(q, candidate.at(model, t, candidate.q.front(), done));
            if (off_me > io.start_tolerance_me)
              error = "trajectory: starts " + std::to_string(off_me) +
                      " me from the robot (robot_io.start_tolerance_me " +
                      std::to_string(io.start_tolerance_me) + ")";
          }
          if (!error.empty()) {
            ++stats.trajectories_refused;
            log << "sim_robot: refused at t = " << t << " s: " << error << '\n';
            return;
          }
          followed = std::move(candidate);
          last_command_s = t;
          ++stats.trajectories_accepted;
        });
    if (!followed.empty() && t - last_command_s > io.command_timeout_s) {
      followed.clear();
      ++stats.command_timeouts;
      log << "sim_robot: no command for " << t - last_command_s << " s at t = " << t
          << " s: stopped\n";
    }
    if (!followed.empty()) {
      bool done = false;
      q = followed.at(model, t, q, done);
      if (done) followed.clear();
    }

    // The robot's view and state at t.
    const Isometry3 T_W_B = model.camera_body_pose(q);
    camera.render(optical_from_body(T_W_B), frame, config.seed + stats.frames);
    frame.stamp_s = t;
    image_writer.fill(frame, io.camera_frame, image, info);
    (void)dds_write(depth_writer, &image);
    (void)dds_write(info_writer, &info);
    robot_io::RosPoseStamped pose{};
    pose.header.stamp = robot_io::to_ros_time(t);
    std::string world_frame = io.world_frame;
    pose.header.frame_id = world_frame.data();
    pose.pose = robot_io::to_ros_pose(T_W_B);
    (void)dds_write(pose_writer, &pose);
    const robot_io::RosClock clock{robot_io::to_ros_time(t)};
    (void)dds_write(clock_writer, &clock);
    ++stats.frames;

    std::this_thread::sleep_until(
        wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>((t + period_s) / options.speed)));
  }
  return stats;
}

namespace {
std::atomic<bool> g_stop{false};
extern "C" void request_stop(int) {
  g_stop.store(true, std::memory_order_relaxed);
}
}  // namespace

int sim_robot_command(const std::string& config_file, const std::vector<std::string>& overrides,
                      const SimRobotOptions& options, std::ostream& out, std::ostream& err) {
  try {
    const RunConfig config = load_run_config(config_file, overrides);
    g_stop.store(false);
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    const SimRobotStats s = run_sim_robot(config, options, err, &g_stop);
    out << "sim_robot: " << s.frames << " frames, " << s.sim_time_s << " s of sim time, "
        << s.trajectories_accepted << " trajectories accepted, " << s.trajectories_refused
        << " refused, " << s.command_timeouts << " command time-outs\n";
    return 0;
  } catch (const std::exception& e) {
    err << "vantage sim_robot: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace vantage::controller
