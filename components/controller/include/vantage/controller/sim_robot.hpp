// `vantage sim_robot CONFIG`: the simulated robot on the far side of robot_io's DDS topics
// (issue 15, docs/robot_io.md). It owns the run config's scene, robot and Embree camera; every
// camera period (timing.t_map_s of sim time) it moves the robot along the newest trajectory it
// accepted, renders a depth frame there and publishes the depth image, its camera info, the
// robot's state and the clock (sim time, ROS's use_sim_time convention). Like a real driver it
// stops by itself when no trajectory arrived for robot_io.command_timeout_s. A trajectory
// (waypoints at its header stamp + time_from_start, sim time) replaces the one being followed;
// it is refused when both its first point and the configuration it gives for now lie farther
// than robot_io.start_tolerance_me from where the robot is.
// A free-flyer publishes its camera body's pose and follows MultiDOFJointTrajectory; an arm
// publishes its joint states (the Simbody plant's realized positions; the camera pose too, for
// viewers) and follows JointTrajectory, its joints by their URDF names. The depth images keep
// the arm's own pixels, as a real camera's do.
#pragma once

#include <atomic>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "vantage/controller/run_config.hpp"

namespace vantage::controller {

struct SimRobotOptions {
  double speed = 1.0;         // sim seconds per wall second (> 0; the clock topic tells which)
  double duration_s = 0.0;    // sim time to run; 0: until stop
  double start_time_s = 0.0;  // sim time of the first frame (a restart continues the clock)
  // Real time: stamps are the system clock's (ROS time, seconds since the epoch), speed 1; for a
  // controller without robot_io.use_sim_time. start_time_s is then ignored.
  bool realtime = false;
  // Where the robot starts instead of the config's start (a restart from the last state): the
  // robot's configuration vector (free-flyer: x y z qw qx qy qz of the camera body; arm: joint
  // positions, rad or m). Empty: the config's.
  std::vector<double> start;
};

struct SimRobotStats {
  std::uint64_t frames = 0;
  std::uint64_t trajectories_accepted = 0;
  std::uint64_t trajectories_refused = 0;  // bad message, wrong joint, too far from the robot
  std::uint64_t command_timeouts = 0;      // times the robot stopped for want of commands
  double sim_time_s = 0.0;
};

// Runs until options.duration_s of sim time after options.start_time_s has passed or *stop becomes
// true. Logs one line per event (refused trajectory, command timeout) to `log`. Throws ConfigError
// / std::runtime_error (one line) for a config it cannot serve or DDS that cannot start.
SimRobotStats run_sim_robot(const RunConfig& config, const SimRobotOptions& options,
                            std::ostream& log, const std::atomic<bool>* stop = nullptr);

// `vantage sim_robot CONFIG [--set key=value]... [--speed X] [--duration S] [--start-time S]
// [--start Q,...]`: runs until the
// duration or SIGINT/SIGTERM, then prints one summary line. Errors: one line on `err`, exit 1.
int sim_robot_command(const std::string& config_file, const std::vector<std::string>& overrides,
                      const SimRobotOptions& options, std::ostream& out, std::ostream& err);

}  // namespace vantage::controller
