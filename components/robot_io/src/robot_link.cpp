#include "vantage/robot_io/robot_link.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "vantage/robot/free_flyer.hpp"

namespace vantage::robot_io {

namespace {

// Whether the n-th drop of a kind gets a log line: the first 20, then every 1000th, so that a
// misbehaving publisher cannot flood the log (RobotLinkStats counts every one).
bool log_this_drop(std::uint64_t n) {
  return n <= 20 || n % 1000 == 0;
}

template <class... Parts>
std::string line(const Parts&... parts) {
  std::ostringstream os;
  os << std::setprecision(6);
  (os << ... << parts);
  return os.str();
}

}  // namespace

RobotLink::RobotLink(const RobotLinkConfig& config, robot::RobotModelPtr robot,
                     std::shared_ptr<runtime::ExternalClock> clock, std::ostream& log)
    : config_(config),
      robot_(std::move(robot)),
      clock_(std::move(clock)),
      log_(log),
      dds_(config.io.domain_id),
      wall_start_(std::chrono::steady_clock::now()),
      states_(robot_, StateBufferConfig{.capacity = 256,
                                        .max_gap_s = config.io.max_state_gap_s,
                                        .max_extrapolation_s = 0.0}) {
  if (config_.io.use_sim_time && !clock_)
    throw std::invalid_argument("robot link: use_sim_time needs an external clock");
  if (!(config_.t_map_s > 0.0)) throw std::invalid_argument("robot link: t_map_s must be > 0");
  const RobotIoConfig& io = config_.io;
  const bool arm = !config_.joint_names.empty();
  depth_reader_ =
      dds_.make_reader(io.depth_topic, sensor_msgs_msg_dds__Image__desc, Delivery::kBestEffort, 2);
  info_reader_ = dds_.make_reader(io.camera_info_topic, sensor_msgs_msg_dds__CameraInfo__desc,
                                  Delivery::kBestEffort);
  state_reader_ =
      arm ? dds_.make_reader(io.joint_state_topic, sensor_msgs_msg_dds__JointState__desc,
                             Delivery::kBestEffort, 16)
          : dds_.make_reader(io.pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
                             Delivery::kBestEffort, 16);
  if (io.use_sim_time)
    clock_reader_ =
        dds_.make_reader(io.clock_topic, rosgraph_msgs_msg_dds__Clock__desc, Delivery::kBestEffort);
  trajectory_writer_ =
      arm ? dds_.make_writer(io.trajectory_topic, trajectory_msgs_msg_dds__JointTrajectory__desc,
                             Delivery::kReliable)
          : dds_.make_writer(io.trajectory_topic,
                             trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc,
                             Delivery::kReliable);
  waitset_ = dds_create_waitset(dds_.get());
  if (waitset_ < 0)
    telemetry::throw_start_error("robot io", io.domain_id, "dds_create_waitset", waitset_);
  for (dds_entity_t reader : {depth_reader_, info_reader_, state_reader_, clock_reader_}) {
    if (reader == 0) continue;
    const dds_entity_t condition = dds_create_readcondition(reader, DDS_ANY_STATE);
    if (condition < 0 || dds_waitset_attach(waitset_, condition, condition) < 0)
      telemetry::throw_start_error("robot io", io.domain_id, "dds_waitset_attach", condition);
  }
  pose_points_.resize(2);
  joint_points_.resize(2);
  for (JointWaypoint& w : joint_points_) w.positions.resize(config_.joint_names.size());
  joint_positions_.resize(config_.joint_names.size());
}

double RobotLink::wall_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
}

void RobotLink::start_time_origin() {
  if (!config_.io.use_sim_time) {
    // Executor time 0 is now: ROS time is the system clock's. What came before was stamped on
    // the previous base: the states go (the newest is kept for the start), pending frames too.
    const double offset_s =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    newest_state_s_ -= offset_s - ros_offset_s_;
    ros_offset_s_ = offset_s;
    states_.clear();
    for (; pending_size_ > 0; --pending_size_) {
      pending_[pending_head_].frame.reset();
      pending_head_ = (pending_head_ + 1) % kMaxPendingFrames;
    }
  }
  const double now = wall_s();
  last_image_wall_s_ = std::max(last_image_wall_s_, now);
  last_state_wall_s_ = std::max(last_state_wall_s_, now);
  last_command_wall_s_.store(now, std::memory_order_relaxed);
}

robot::Configuration RobotLink::wait_for_robot() {
  const RobotIoConfig& io = config_.io;
  std::vector<DepthFramePtr> ignored;
  while (true) {
    (void)dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(50));
    take_all(ignored);
    ignored.clear();
    const bool clock_ok = !io.use_sim_time || clock_->started();
    if (have_state_ && clock_ok) return newest_state_;
    if (wall_s() > io.connect_timeout_s) {
      const std::string topic =
          !have_state_ ? (config_.joint_names.empty() ? io.pose_topic : io.joint_state_topic)
                       : io.clock_topic;
      throw std::runtime_error(line("robot io: nothing on ", dds_topic_name(topic), " after ",
                                    io.connect_timeout_s,
                                    " s (robot_io.connect_timeout_s; is the "
                                    "robot running on DDS domain ",
                                    io.domain_id, "?)"));
    }
  }
}

void RobotLink::take_all(std::vector<DepthFramePtr>& frames_out) {
  if (clock_reader_ != 0) {
    take_each<RosClock>(clock_reader_, [&](const RosClock& msg) {
      double t = 0.0;
      if (decode_time(msg.clock, t).empty()) {
        clock_->advance_to(t);
        ++stats_.clock_ticks;
      }
    });
  }
  take_states();
  take_images();
  pair_pending(frames_out);
}

void RobotLink::take_states() {
  const double wall = wall_s();
  auto accept = [&](double ros_stamp_s, const robot::Configuration& q) {
    const double stamp = to_local_s(ros_stamp_s);
    if (!states_.push(stamp, q)) {
      ++stats_.states_rejected;
      return;
    }
    ++stats_.states_received;
    const Vec3 position = robot_->camera_body_pose(q).translation();
    if (have_state_) stats_.distance_traveled_m += (position - newest_position_).norm();
    newest_position_ = position;
    newest_state_ = q;
    newest_state_s_ = stamp;
    have_state_ = true;
    last_state_wall_s_ = wall;
  };
  if (config_.joint_names.empty()) {
    take_each<RosPoseStamped>(state_reader_, [&](const RosPoseStamped& msg) {
      double stamp = 0.0;
      Isometry3 T_W_B;
      std::string error = decode_time(msg.header.stamp, stamp);
      if (error.empty()) error = decode_pose(msg.pose, T_W_B);
      if (!error.empty()) {
        if (log_this_drop(++stats_.states_rejected))
          log_ << "vantage_controller: robot state dropped: " << error << '\n';
        return;
      }
      accept(stamp, robot::FreeFlyer::configuration_from_pose(T_W_B));
    });
  } else {
    take_each<RosJointState>(state_reader_, [&](const RosJointState& msg) {
      double stamp = 0.0;
      const std::string error =
          decode_joint_state(msg, config_.joint_names, stamp, joint_positions_);
      if (!error.empty()) {
        if (log_this_drop(++stats_.states_rejected))
          log_ << "vantage_controller: joint state dropped: " << error << '\n';
        return;
      }
      accept(stamp,
             Eigen::Map<const Eigen::VectorXd>(joint_positions_.data(),
                                               static_cast<Eigen::Index>(joint_positions_.size())));
    });
  }
}

void RobotLink::take_images() {
  take_newest<RosCameraInfo>(info_reader_, [&](const RosCameraInfo& msg) {
    info_.width = msg.width;
    info_.height = msg.height;
    for (int i = 0; i < 9; ++i) info_.k[i] = msg.k[i];
    have_info_ = true;
  });
  take_each<RosImage>(depth_reader_, [&](const RosImage& msg) {
    ++stats_.images_received;
    std::shared_ptr<DepthFrame> frame = acquire_frame();
    std::string error = have_info_ ? decode_depth_image(msg, info_, config_.camera, *frame)
                                   : std::string("no camera info received yet");
    if (!error.empty()) {
      if (log_this_drop(++stats_.images_rejected))
        log_ << "vantage_controller: depth image dropped: " << error << '\n';
      return;
    }
    if (frame->stamp_s <= newest_image_ros_s_) {
      // Mapping takes frames in time order, once each; a repeat or a late one is counted only
      // (no log line: a misbehaving publisher must not flood the log).
      ++stats_.images_out_of_order;
      return;
    }
    newest_image_ros_s_ = frame->stamp_s;
    frame->stamp_s = to_local_s(frame->stamp_s);
    frame->sequence = sequence_++;
    last_image_wall_s_ = wall_s();
    if (pending_size_ == kMaxPendingFrames) {
      ++stats_.frames_unpaired;
      log_ << "vantage_controller: depth frame at " << pending_[pending_head_].frame->stamp_s
           << " s dropped: no robot state for it while " << kMaxPendingFrames
           << " newer frames arrived\n";
      pending_[pending_head_].frame.reset();
      pending_head_ = (pending_head_ + 1) % kMaxPendingFrames;
      --pending_size_;
    }
    pending_[(pending_head_ + pending_size_) % kMaxPendingFrames] = {std::move(frame),
                                                                     last_image_wall_s_};
    ++pending_size_;
  });
}

std::shared_ptr<DepthFrame> RobotLink::acquire_frame() {
  for (std::shared_ptr<DepthFrame>& f : frame_pool_) {
    if (f.use_count() == 1) {
      // The last other holder's release (acq_rel) happens before the reuse.
      std::atomic_thread_fence(std::memory_order_acquire);
      return f;
    }
  }
  auto f = std::make_shared<DepthFrame>();
  if (frame_pool_.size() < kMaxPooledFrames) frame_pool_.push_back(f);
  return f;
}

void RobotLink::pair_pending(std::vector<DepthFramePtr>& frames_out) {
  robot::Configuration q;
  while (pending_size_ > 0) {
    Pending& p = pending_[pending_head_];
    const StateLookup result = states_.lookup(p.frame->stamp_s, q);
    if (result == StateLookup::kOk) {
      p.frame->T_W_C = robot_->camera_pose(q);
      frames_out.push_back(std::move(p.frame));
      ++stats_.frames_paired;
    } else if ((result == StateLookup::kFromTheFuture || result == StateLookup::kEmpty) &&
               wall_s() - p.received_wall_s <= config_.io.stale_timeout_s) {
      break;  // its state may still come; later frames wait behind it
    } else {
      ++stats_.frames_unpaired;
      log_ << "vantage_controller: depth frame at " << p.frame->stamp_s
           << " s dropped: " << to_string(result) << '\n';
    }
    p.frame.reset();
    pending_head_ = (pending_head_ + 1) % kMaxPendingFrames;
    --pending_size_;
  }
}

void RobotLink::fill_trajectory(std::size_t points, double local_stamp_s) {
  if (config_.joint_names.empty()) {
    pose_points_.resize(points);
    multidof_writer_.fill(to_ros_s(local_stamp_s), config_.io.world_frame, config_.io.body_joint,
                          pose_points_, multidof_msg_);
    (void)dds_write(trajectory_writer_, &multidof_msg_);
  } else {
    joint_points_.resize(points);
    joint_writer_.fill(to_ros_s(local_stamp_s), config_.joint_names, joint_points_, joint_msg_);
    (void)dds_write(trajectory_writer_, &joint_msg_);
  }
  ++stats_.trajectories_sent;
}

void RobotLink::send_hold(const robot::Configuration& q, double local_stamp_s) {
  std::lock_guard<std::mutex> lock(send_mutex_);
  if (config_.joint_names.empty()) {
    pose_points_.resize(1);
    pose_points_[0] = {0.0, robot::FreeFlyer::pose_from_configuration(q)};
  } else {
    joint_points_.resize(1);
    joint_points_[0].time_s = 0.0;
    joint_points_[0].positions.assign(q.data(), q.data() + q.size());
  }
  fill_trajectory(1, local_stamp_s);
}

void RobotLink::send_move(const robot::Configuration& q0, const robot::Configuration& q1,
                          double arrival_s) {
  const double local_stamp_s = arrival_s - config_.t_map_s;
  std::lock_guard<std::mutex> lock(send_mutex_);
  if (config_.joint_names.empty()) {
    pose_points_.resize(2);
    pose_points_[0] = {0.0, robot::FreeFlyer::pose_from_configuration(q0)};
    pose_points_[1] = {config_.t_map_s, robot::FreeFlyer::pose_from_configuration(q1)};
  } else {
    joint_points_.resize(2);
    joint_points_[0].time_s = 0.0;
    joint_points_[0].positions.assign(q0.data(), q0.data() + q0.size());
    joint_points_[1].time_s = config_.t_map_s;
    joint_points_[1].positions.assign(q1.data(), q1.data() + q1.size());
  }
  fill_trajectory(2, local_stamp_s);
}

RobotInputComponent::RobotInputComponent(std::shared_ptr<RobotLink> link) : link_(std::move(link)) {
  ready_.reserve(2 * RobotLink::kMaxPendingFrames);
}

bool RobotInputComponent::step(runtime::Context& context) {
  (void)dds_waitset_wait(link_->waitset_, nullptr, 0, DDS_MSECS(20));
  link_->take_all(ready_);
  for (DepthFramePtr& f : ready_) (void)frames.try_push(std::move(f));
  ready_.clear();
  if (const auto c = command.read(); c.value != nullptr && c.is_new && !c.value->held) {
    commands_[(commands_head_ + commands_size_) % kCommandsKept] = {c.value->stamp_s,
                                                                    c.value->configuration};
    if (commands_size_ == kCommandsKept) {
      commands_head_ = (commands_head_ + 1) % kCommandsKept;
    } else {
      ++commands_size_;
    }
  }
  if (link_->have_state_ && link_->newest_state_s_ != last_state_pushed_s_) {
    last_state_pushed_s_ = link_->newest_state_s_;
    check_tracking();
    execution::RobotState s;
    s.configuration = link_->newest_state_;
    s.stamp_s = link_->newest_state_s_;
    s.distance_traveled_m = link_->stats_.distance_traveled_m;
    s.idle = false;
    (void)state.try_push(std::move(s));
  }
  watch(context.now_s());
  return true;
}

void RobotInputComponent::restart_from_measured() {
  ++override_.restart;
  override_.configuration = link_->newest_state_;
  ++link_->stats_.restarts;
  commands_size_ = 0;
  off_track_ = 0;
}

void RobotInputComponent::check_tracking() {
  RobotLink& l = *link_;
  if (l.holding() || commands_size_ == 0) return;
  // The newest command due by the state's stamp.
  const Command* due = nullptr;
  for (std::size_t i = 0; i < commands_size_; ++i) {
    const Command& c = commands_[(commands_head_ + i) % kCommandsKept];
    if (c.arrival_s <= l.newest_state_s_ + 1e-6) due = &c;
  }
  if (due == nullptr) return;
  const double off_me = l.robot().distance(due->q, l.newest_state_);
  if (off_me <= l.config_.io.start_tolerance_me) {
    off_track_ = 0;
    return;
  }
  if (++off_track_ < 3) return;
  restart_from_measured();
  (void)override_output.try_push(execution::ExecutionOverride(override_));
  l.log_ << "vantage_controller: the robot is " << std::setprecision(3) << off_me
         << " me off its command (robot_io.start_tolerance_me " << l.config_.io.start_tolerance_me
         << "): execution restarts from the robot's measured state\n"
         << std::flush;
}

void RobotInputComponent::watch(double now_local_s) {
  RobotLink& l = *link_;
  const RobotIoConfig& io = l.config_.io;
  const double wall = l.wall_s();
  const double since_image = wall - l.last_image_wall_s_;
  const double since_state = wall - l.last_state_wall_s_;
  const double since_command = wall - l.last_command_wall_s_.load(std::memory_order_relaxed);
  if (!l.holding()) {
    std::string reason;
    if (since_image > io.stale_timeout_s) {
      reason = line("no depth image for ", since_image, " s (robot_io.stale_timeout_s ",
                    io.stale_timeout_s, ")");
    } else if (since_state > io.stale_timeout_s) {
      reason = line("no robot state for ", since_state, " s (robot_io.stale_timeout_s ",
                    io.stale_timeout_s, ")");
    } else if (since_command > io.stall_timeout_s) {
      reason = line("no command from execution for ", since_command,
                    " s (robot_io.stall_timeout_s ", io.stall_timeout_s, ")");
    }
    if (reason.empty()) return;
    l.holding_.store(true, std::memory_order_release);
    ++l.stats_.holds;
    hold_began_wall_s_ = wall;
    images_at_hold_ = l.stats_.frames_paired;
    states_at_hold_ = l.stats_.states_received;
    override_.hold = true;
    (void)override_output.try_push(execution::ExecutionOverride(override_));
    if (l.have_state_) l.send_hold(l.newest_state_, now_local_s);
    l.log_ << "vantage_controller: holding the robot: " << reason << '\n' << std::flush;
    return;
  }
  // Resume once fresh frames and states arrive again.
  const bool fresh = l.stats_.frames_paired > images_at_hold_ &&
                     l.stats_.states_received > states_at_hold_ &&
                     since_image <= io.stale_timeout_s && since_state <= io.stale_timeout_s;
  if (!fresh) return;
  const auto c = command.read();
  const bool restart =
      c.value == nullptr || c.value->configuration.size() == 0 ||
      l.robot().distance(c.value->configuration, l.newest_state_) > io.start_tolerance_me;
  if (restart) restart_from_measured();
  override_.hold = false;
  (void)override_output.try_push(execution::ExecutionOverride(override_));
  l.stats_.held_s += wall - hold_began_wall_s_;
  l.last_command_wall_s_.store(wall, std::memory_order_relaxed);
  l.holding_.store(false, std::memory_order_release);
  l.log_ << "vantage_controller: resumed after holding " << std::setprecision(3)
         << wall - hold_began_wall_s_ << " s"
         << (restart ? ": execution restarts from the robot's measured state" : "") << '\n'
         << std::flush;
}

void RobotInputComponent::shutdown() {
  if (link_->have_state_) link_->send_hold(link_->newest_state_, link_->newest_state_s_);
}

RobotCommandComponent::RobotCommandComponent(std::shared_ptr<RobotLink> link)
    : link_(std::move(link)) {}

bool RobotCommandComponent::step(runtime::Context&) {
  const auto v = command.read();
  if (v.value == nullptr || !v.is_new) return false;
  const execution::RobotState& s = *v.value;
  link_->last_command_wall_s_.store(link_->wall_s(), std::memory_order_relaxed);
  // After a restart the previous command lies elsewhere: the trajectory starts at the new one.
  if (!have_previous_ ||
      link_->robot().distance(previous_, s.configuration) > link_->config().io.start_tolerance_me) {
    previous_ = s.configuration;
    have_previous_ = true;
  }
  // Trajectories start where the robot is (as a ROS trajectory controller's do): the newest
  // measured state when it is at most two periods old, else the previous command.
  const double period_s = link_->config().t_map_s;
  const auto m = measured.read();
  const bool fresh = m.value != nullptr &&
                     m.value->configuration.size() == s.configuration.size() &&
                     m.value->stamp_s >= s.stamp_s - 3.0 * period_s;
  const robot::Configuration& from = fresh ? m.value->configuration : previous_;
  if (!link_->holding() && !s.held) link_->send_move(from, s.configuration, s.stamp_s);
  previous_ = s.configuration;
  return true;
}

}  // namespace vantage::robot_io
