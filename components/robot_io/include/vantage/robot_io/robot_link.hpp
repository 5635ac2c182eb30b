// The controller's side of robot I/O (vantage_controller, docs/robot_io.md): two runtime
// components around one DDS participant.
//
//  - RobotInputComponent ("robot_input"): the robot I/O thread. Each step waits up to 20 ms on a
//    DDS waitset, then takes the clock (use_sim_time: it drives the executor's ExternalClock),
//    the robot's states (joint states for an arm, the camera body's pose for a free-flyer) into
//    a StateBuffer, and depth images with their camera info; each image that decodes against the
//    configured camera is paired with the robot state at its stamp and leaves as a DepthFrame
//    with T_W_C. Images that do not decode (size, encoding, data) and frames without a state
//    are dropped, counted and logged in one line each. It is also the watchdog: when no depth
//    frame or no robot state arrived for robot_io.stale_timeout_s, or execution sent no command
//    for robot_io.stall_timeout_s (wall-clock s), it holds: a hold trajectory (the robot's
//    latest state) goes out once and ExecutionOverride::hold stops the command. When data
//    returns it resumes, restarting execution from the measured state if the robot is farther
//    than robot_io.start_tolerance_me from the command. It also watches the robot follow: when
//    three states in a row lie farther than start_tolerance_me from the command due at their
//    stamp (a robot that refuses or cannot follow the trajectories), execution restarts from
//    the measured state.
//  - RobotCommandComponent ("robot_command"): on each execution state, unless held, sends a
//    trajectory from where the robot was last measured (now; the previous command when no
//    state came for two periods) to the new command (its stamp: now + T_map, with
//    ExecutionConfig::command_lead_s = T_map), at the velocity D_map / T_map; each one also
//    keeps the robot's command timeout from running out.
//
// Ports: robot_input: "frames" (DepthFramePtr), "state" (RobotState, measured), "override"
// (ExecutionOverride, to execution.override), "command" (latest input, execution.state);
// robot_command: "command" (latest input, execution.state), "robot" (optional latest input,
// robot_input.state).
// Thread safety: each component is stepped by its executor thread; they share the RobotLink,
// whose cross-thread state is atomic and whose DDS writers are thread-safe.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/execution/execution.hpp"
#include "vantage/robot/robot_model.hpp"
#include "vantage/robot_io/dds_io.hpp"
#include "vantage/robot_io/robot_io_config.hpp"
#include "vantage/robot_io/ros2_messages.hpp"
#include "vantage/robot_io/state_buffer.hpp"
#include "vantage/runtime/component.hpp"
#include "vantage/runtime/external_clock.hpp"

namespace vantage::robot_io {

struct RobotLinkConfig {
  RobotIoConfig io;
  CameraIntrinsics camera;  // the depth images' camera (size and K checked; its range kept)
  // An arm's joints in the order of its configuration; empty: a free-flyer (PoseStamped in,
  // MultiDOFJointTrajectory out).
  std::vector<std::string> joint_names;
  double t_map_s = 0.2;  // the execution period: trajectory points this far apart (s)
};

// Counters of the robot link (read after the run, or approximately while it runs).
struct RobotLinkStats {
  std::uint64_t images_received = 0;
  std::uint64_t frames_paired = 0;    // left as DepthFrames
  std::uint64_t images_rejected = 0;  // did not decode: size, encoding, data, no info
  // Stamped at or before an image already taken (a duplicate, or delivered out of order).
  std::uint64_t images_out_of_order = 0;
  std::uint64_t frames_unpaired = 0;  // no robot state at the stamp
  std::uint64_t states_received = 0;
  std::uint64_t states_rejected = 0;  // not decodable, out of order, invalid
  std::uint64_t clock_ticks = 0;
  std::uint64_t trajectories_sent = 0;
  std::uint64_t holds = 0;           // times the watchdog held the robot
  std::uint64_t restarts = 0;        // resumes and tracking losses that restarted execution
  double distance_traveled_m = 0.0;  // the camera body's, from the measured states
  double held_s = 0.0;               // wall-clock seconds spent holding
};

class RobotLink {
 public:
  // Starts DDS (throws std::runtime_error, one line, when it cannot). `clock`: driven by the
  // clock topic when config.io.use_sim_time (required then).
  RobotLink(const RobotLinkConfig& config, robot::RobotModelPtr robot,
            std::shared_ptr<runtime::ExternalClock> clock, std::ostream& log);
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  // Before the run: waits (wall clock) until a robot state and, with use_sim_time, the clock
  // have arrived; returns the newest state. Throws std::runtime_error naming the topic that
  // stayed silent after robot_io.connect_timeout_s.
  robot::Configuration wait_for_robot();
  // Right before the executor runs: without use_sim_time, executor time 0 is now (stamps are
  // converted with that offset, to within the threads' start, about a millisecond; the states
  // received before are dropped, the newest kept); the watchdog's timers start.
  void start_time_origin();

  // Executor time (the clock topic's, or seconds since this link started) to ROS time and back.
  double to_ros_s(double local_s) const { return local_s + ros_offset_s_; }
  double to_local_s(double ros_s) const { return ros_s - ros_offset_s_; }

  // Sends a hold trajectory: the robot stays at q. Any thread.
  void send_hold(const robot::Configuration& q, double local_stamp_s);
  // Sends a trajectory from q0 one execution period before arrival_s to q1 at arrival_s.
  void send_move(const robot::Configuration& q0, const robot::Configuration& q1, double arrival_s);

  bool holding() const { return holding_.load(std::memory_order_acquire); }
  const RobotLinkStats& stats() const { return stats_; }
  const RobotLinkConfig& config() const { return config_; }
  const robot::RobotModel& robot() const { return *robot_; }
  // For more endpoints before the run (the viewer's).
  RobotIoParticipant& participant() { return dds_; }

 private:
  friend class RobotInputComponent;
  friend class RobotCommandComponent;

  // One pass over the readers (no waiting): clock, states, images.
  void take_all(std::vector<DepthFramePtr>& frames_out);
  void take_states();
  void take_images();
  void pair_pending(std::vector<DepthFramePtr>& frames_out);
  void fill_trajectory(std::size_t points, double local_stamp_s);
  double wall_s() const;

  RobotLinkConfig config_;
  robot::RobotModelPtr robot_;
  std::shared_ptr<runtime::ExternalClock> clock_;
  std::ostream& log_;
  RobotIoParticipant dds_;
  dds_entity_t depth_reader_ = 0, info_reader_ = 0, state_reader_ = 0, clock_reader_ = 0;
  dds_entity_t trajectory_writer_ = 0;
  dds_entity_t waitset_ = 0;
  double ros_offset_s_ = 0.0;
  std::chrono::steady_clock::time_point wall_start_;

  // Input side (robot_input's thread).
  StateBuffer states_;
  bool have_state_ = false;
  robot::Configuration newest_state_;
  Vec3 newest_position_ = Vec3::Zero();  // its camera body's, world frame (m)
  double newest_state_s_ = 0.0;
  double last_state_wall_s_ = 0.0;
  double last_image_wall_s_ = 0.0;
  double newest_image_ros_s_ = -1.0;  // ROS stamp of the newest image taken (-1: none yet)
  bool have_info_ = false;
  RosCameraInfo info_{};  // width, height and K of the newest camera info
  struct Pending {
    std::shared_ptr<DepthFrame> frame;
    double received_wall_s = 0.0;
  };
  // Frames waiting for their robot state: a ring of kMaxPendingFrames (no allocation).
 public:
  static constexpr std::size_t kMaxPendingFrames = 4;

 private:
  std::array<Pending, kMaxPendingFrames> pending_;
  std::size_t pending_head_ = 0, pending_size_ = 0;
  // Frames handed out and reused once every holder let go (use_count 1): decoding a frame
  // allocates nothing once the pool has grown to the pipeline's depth.
  std::vector<std::shared_ptr<DepthFrame>> frame_pool_;
  std::shared_ptr<DepthFrame> acquire_frame();

 public:
  static constexpr std::size_t kMaxPooledFrames = 32;  // frames beyond are not kept for reuse
  std::size_t pooled_frames() const { return frame_pool_.size(); }  // input thread only

 private:
  std::vector<double> joint_positions_;
  std::vector<PoseWaypoint> pose_scratch_;
  std::uint64_t sequence_ = 0;

  // Output side (either thread; serialized by the mutex: a hold and a move never interleave).
  std::mutex send_mutex_;
  MultiDofTrajectoryWriter multidof_writer_;
  JointTrajectoryWriter joint_writer_;
  RosMultiDofTrajectory multidof_msg_{};
  RosJointTrajectory joint_msg_{};
  std::vector<PoseWaypoint> pose_points_;
  std::vector<JointWaypoint> joint_points_;

  std::atomic<bool> holding_{false};
  std::atomic<double> last_command_wall_s_{0.0};
  RobotLinkStats stats_;
};

class RobotInputComponent final : public runtime::Component {
 public:
  explicit RobotInputComponent(std::shared_ptr<RobotLink> link);
  bool step(runtime::Context& context) override;
  // Holds the robot where it was last measured (the end of a run).
  void shutdown() override;

  runtime::OutputPort<DepthFramePtr>& frames = add_output<DepthFramePtr>("frames");
  runtime::OutputPort<execution::RobotState>& state = add_output<execution::RobotState>("state");
  runtime::OutputPort<execution::ExecutionOverride>& override_output =
      add_output<execution::ExecutionOverride>("override");
  runtime::InputPort<execution::RobotState>& command =
      add_latest_input<execution::RobotState>("command", runtime::kOptional);

 private:
  void watch(double now_local_s);
  void check_tracking();
  void restart_from_measured();

  std::shared_ptr<RobotLink> link_;
  // The commands sent lately (execution's states, stamped when the robot is to be there), and
  // how many measured states in a row were off them.
  struct Command {
    double arrival_s = 0.0;
    robot::Configuration q;
  };
  static constexpr std::size_t kCommandsKept = 16;
  std::array<Command, kCommandsKept> commands_;  // a ring (no allocation)
  std::size_t commands_head_ = 0, commands_size_ = 0;
  int off_track_ = 0;
  std::vector<DepthFramePtr> ready_;
  execution::ExecutionOverride override_;
  double hold_began_wall_s_ = 0.0;
  double last_state_pushed_s_ = -1.0;
  std::uint64_t images_at_hold_ = 0, states_at_hold_ = 0;
};

class RobotCommandComponent final : public runtime::Component {
 public:
  explicit RobotCommandComponent(std::shared_ptr<RobotLink> link);
  bool step(runtime::Context& context) override;

  runtime::InputPort<execution::RobotState>& command =
      add_latest_input<execution::RobotState>("command");
  runtime::InputPort<execution::RobotState>& measured =
      add_latest_input<execution::RobotState>("robot", runtime::kOptional);

 private:
  std::shared_ptr<RobotLink> link_;
  robot::Configuration previous_;
  bool have_previous_ = false;
};

}  // namespace vantage::robot_io
