#include "vantage/controller/sim_robot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <stdexcept>
#include <thread>
#include <vector>

#include "robot_setup.hpp"
#include "vantage/robot/free_flyer.hpp"
#include "vantage/robot/serial_chain.hpp"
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
  const sim::Scene scene = sim::load_scene(config.require_scene());
  if (!(std::isfinite(options.start_time_s) && options.start_time_s >= 0.0))
    throw std::invalid_argument("sim_robot: --start-time: expected seconds >= 0");
  detail::RobotSetup setup = detail::make_robot(config, scene);
  if (!options.start.empty()) {
    robot::Configuration q0 = Eigen::Map<const Eigen::VectorXd>(
        options.start.data(), static_cast<Eigen::Index>(options.start.size()));
    if (!setup.model->is_valid(q0) || !setup.model->within_bounds(q0))
      throw std::invalid_argument("sim_robot: --start: expected a configuration of " +
                                  setup.model->name() + " within its limits and the scene (" +
                                  std::to_string(setup.model->configuration_size()) + " values)");
    if (!setup.arm)
      q0 = robot::FreeFlyer::configuration_from_pose(
          robot::FreeFlyer::pose_from_configuration(q0));  // normalized
    setup.start = q0;
  }
  const robot::RobotModelPtr model_ptr = setup.model;
  const robot::RobotModel& model = *model_ptr;
  const bool arm = setup.arm != nullptr;
  std::vector<std::string> joint_names;
  if (arm) {
    for (const robot::ChainJoint& j : setup.arm->chain().joints) joint_names.push_back(j.name);
  }
  robot::Configuration q = setup.start;
  // The camera (an arm's through its Simbody plant, the arm in view and not filtered out: what
  // a real camera sees).
  detail::SimCameraComponent camera(
      std::make_shared<const sim::DepthCamera>(scene, config.camera, config.noise),
      std::move(setup), config, scene);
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
  const dds_entity_t state_writer =
      arm ? dds.make_writer(io.joint_state_topic, sensor_msgs_msg_dds__JointState__desc,
                            Delivery::kBestEffort)
          : 0;
  const dds_entity_t trajectory_reader =
      arm ? dds.make_reader(io.trajectory_topic, trajectory_msgs_msg_dds__JointTrajectory__desc,
                            Delivery::kReliable)
          : dds.make_reader(io.trajectory_topic,
                            trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc,
                            Delivery::kReliable);

  SimRobotStats stats;
  robot::Configuration commanded = q;  // where the robot is told to be (an arm's plant lags)
  FollowedTrajectory followed;
  double last_command_s = 0.0;
  robot_io::DepthImageWriter image_writer;
  robot_io::JointStateWriter state_message;
  robot_io::RosImage image;
  robot_io::RosCameraInfo info;
  robot_io::RosJointState joint_state;
  std::vector<PoseWaypoint> pose_waypoints;
  std::vector<robot_io::JointWaypoint> joint_waypoints;
  std::vector<double> positions;
  std::string world_frame = io.world_frame;
  const double period_s = config.timing.t_map_s;
  const auto wall_start = std::chrono::steady_clock::now();

  // A decoded trajectory, checked against where the robot is at t, replaces the one followed.
  auto offer = [&](double t, std::string error, double stamp_s,
                   std::vector<robot::Configuration> qs, const std::vector<double>& times_s) {
    FollowedTrajectory candidate;
    if (error.empty()) {
      for (std::size_t i = 0; i < qs.size(); ++i) {
        if (!model.is_valid(qs[i]) || !model.within_bounds(qs[i])) {
          error = "trajectory: point " + std::to_string(i) + " is outside the robot's limits";
          break;
        }
        candidate.time_s.push_back(stamp_s + times_s[i]);
        candidate.q.push_back(std::move(qs[i]));
      }
    }
    if (error.empty()) {
      // A trajectory replaces the one being followed from now on: the robot must be where it
      // starts (its first point; a controller's trajectory that arrives a period late) or where
      // it says the robot is now (one resent to keep it alive).
      bool done = false;
      const double off_me =
          std::min(model.distance(q, candidate.q.front()),
                   model.distance(q, candidate.at(model, t, candidate.q.front(), done)));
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
  };

  const double t0 =
      options.realtime
          ? std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
                .count()
          : options.start_time_s;
  const double speed = options.realtime ? 1.0 : options.speed;
  last_command_s = t0;
  for (double t = t0; options.duration_s == 0.0 || t <= t0 + options.duration_s + 1e-9;
       t += period_s) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) break;
    stats.sim_time_s = t;

    // Commands: the newest trajectory, checked.
    if (arm) {
      robot_io::take_newest<robot_io::RosJointTrajectory>(
          trajectory_reader, [&](const robot_io::RosJointTrajectory& msg) {
            std::string error =
                robot_io::decode_joint_trajectory(msg, joint_names, joint_waypoints);
            double stamp_s = 0.0;
            if (error.empty()) error = robot_io::decode_time(msg.header.stamp, stamp_s);
            std::vector<robot::Configuration> qs;
            std::vector<double> times;
            if (error.empty()) {
              for (const robot_io::JointWaypoint& w : joint_waypoints) {
                qs.push_back(Eigen::Map<const Eigen::VectorXd>(
                    w.positions.data(), static_cast<Eigen::Index>(w.positions.size())));
                times.push_back(w.time_s);
              }
            }
            offer(t, std::move(error), stamp_s, std::move(qs), times);
          });
    } else {
      robot_io::take_newest<robot_io::RosMultiDofTrajectory>(
          trajectory_reader, [&](const robot_io::RosMultiDofTrajectory& msg) {
            std::string error = robot_io::decode_multidof_trajectory(msg, pose_waypoints);
            double stamp_s = 0.0;
            if (error.empty()) error = robot_io::decode_time(msg.header.stamp, stamp_s);
            if (error.empty() && (msg.joint_names._length != 1 ||
                                  std::string_view(msg.joint_names._buffer[0]) != io.body_joint))
              error = "trajectory: joint is not '" + io.body_joint + "'";
            std::vector<robot::Configuration> qs;
            std::vector<double> times;
            if (error.empty()) {
              for (const PoseWaypoint& w : pose_waypoints) {
                qs.push_back(robot::FreeFlyer::configuration_from_pose(w.T_W_B));
                times.push_back(w.time_s);
              }
            }
            offer(t, std::move(error), stamp_s, std::move(qs), times);
          });
    }
    if (!followed.empty() && t - last_command_s > io.command_timeout_s) {
      followed.clear();
      commanded = q;  // hold where the robot is
      ++stats.command_timeouts;
      log << "sim_robot: no command for " << t - last_command_s << " s at t = " << t
          << " s: stopped\n";
    }
    if (!followed.empty()) {
      bool done = false;
      commanded = followed.at(model, t, commanded, done);
      if (done) followed.clear();
    }

    // The robot's view and state at t.
    const DepthFramePtr frame = camera.render_at(commanded, t, t, /*self_filter=*/false);
    q = camera.realized();
    image_writer.fill(*frame, io.camera_frame, image, info);
    (void)dds_write(depth_writer, &image);
    (void)dds_write(info_writer, &info);
    robot_io::RosPoseStamped pose{};
    pose.header.stamp = robot_io::to_ros_time(t);
    pose.header.frame_id = world_frame.data();
    pose.pose = robot_io::to_ros_pose(model.camera_body_pose(q));
    (void)dds_write(pose_writer, &pose);
    if (arm) {
      positions.assign(q.data(), q.data() + q.size());
      state_message.fill(t, joint_names, positions, joint_state);
      (void)dds_write(state_writer, &joint_state);
    }
    const robot_io::RosClock clock{robot_io::to_ros_time(t)};
    (void)dds_write(clock_writer, &clock);
    ++stats.frames;

    std::this_thread::sleep_until(wall_start +
                                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>((t + period_s - t0) / speed)));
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
