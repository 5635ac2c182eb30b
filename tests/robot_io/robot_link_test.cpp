// RobotInputComponent and RobotCommandComponent against a robot played by this test over DDS
// (loopback profile): frames paired with the robot state at their stamp, the clock driving the
// external clock, bad images and states dropped with one line each, the watchdog's hold, and the
// trajectories sent.
#include "vantage/robot_io/robot_link.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "vantage/robot/free_flyer.hpp"
#include "vantage/runtime/graph.hpp"
#include "vantage/testing/allocation_counter.hpp"

namespace vantage::robot_io {
namespace {

struct Sink final : runtime::Component {
  bool step(runtime::Context&) override { return false; }
  runtime::InputPort<DepthFramePtr>& frames = add_input<DepthFramePtr>("frames");
  runtime::InputPort<execution::ExecutionOverride>& override_input =
      add_latest_input<execution::ExecutionOverride>("override");
  runtime::InputPort<execution::RobotState>& state =
      add_latest_input<execution::RobotState>("state");
};

// Publishes what a robot would: execution's states for the command component.
struct Commander final : runtime::Component {
  bool step(runtime::Context&) override { return false; }
  runtime::OutputPort<execution::RobotState>& out = add_output<execution::RobotState>("out");
};

CameraIntrinsics small_camera() {
  CameraIntrinsics c;
  c.width_px = 8;
  c.height_px = 6;
  c.fx_px = c.fy_px = 6.0;
  c.cx_px = 3.5;
  c.cy_px = 2.5;
  return c;
}

class RobotLinkTest : public ::testing::Test {
 protected:
  RobotLinkTest() {
    setenv("CYCLONEDDS_URI",
           ("file://" + std::string(VANTAGE_SOURCE_DIR) + "/config/dds/loopback.xml").c_str(), 1);
    const int domain = 1 + static_cast<int>(::getpid() % 230);
    robot::FreeFlyerConfig ff;
    ff.bounds = Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)};
    robot_ = std::make_shared<const robot::FreeFlyer>(ff);
    RobotLinkConfig config;
    config.io.domain_id = domain;
    config.io.use_sim_time = true;
    config.io.stale_timeout_s = 0.3;
    config.io.stall_timeout_s = 30.0;
    config.camera = small_camera();
    config.t_map_s = 0.2;
    clock_ = std::make_shared<runtime::ExternalClock>();
    link_ = std::make_shared<RobotLink>(config, robot_, clock_, log_);
    runtime::GraphBuilder b;
    input_ = &b.add<RobotInputComponent>("robot_input", {}, link_);
    command_ = &b.add<RobotCommandComponent>("robot_command", {}, link_);
    sink_ = &b.add<Sink>("sink", {});
    commander_ = &b.add<Commander>("commander", {});
    b.connect("robot_input.frames", "sink.frames", {.capacity = 16});
    b.connect("robot_input.override", "sink.override");
    b.connect("robot_input.state", "sink.state");
    b.connect("commander.out", "robot_input.command");
    b.connect("commander.out", "robot_command.command");
    graph_ = std::make_unique<runtime::Graph>(b.build());

    robot_dds_ = std::make_unique<RobotIoParticipant>(domain);
    const RobotIoConfig& io = config.io;
    pose_ = robot_dds_->make_writer(io.pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
                                    Delivery::kBestEffort);
    info_ = robot_dds_->make_writer(io.camera_info_topic, sensor_msgs_msg_dds__CameraInfo__desc,
                                    Delivery::kBestEffort);
    image_ = robot_dds_->make_writer(io.depth_topic, sensor_msgs_msg_dds__Image__desc,
                                     Delivery::kBestEffort);
    clock_writer_ = robot_dds_->make_writer(io.clock_topic, rosgraph_msgs_msg_dds__Clock__desc,
                                            Delivery::kBestEffort);
    trajectory_ = robot_dds_->make_reader(io.trajectory_topic,
                                          trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc,
                                          Delivery::kReliable, 4);
    T_W_B_.translation() = Vec3(0.1, -0.2, 1.0);
    link_->start_time_origin();
  }

  void step() {
    runtime::Context ctx = runtime::ContextAccess::make(name_, clock_->now_s(), false);
    (void)input_->step(ctx);
  }
  void publish_state(double t) {
    RosPoseStamped pose{};
    pose.header.stamp = to_ros_time(t);
    pose.header.frame_id = frame_.data();
    pose.pose = to_ros_pose(T_W_B_);
    ASSERT_GE(dds_write(pose_, &pose), 0);
    const RosClock clock{to_ros_time(t)};
    ASSERT_GE(dds_write(clock_writer_, &clock), 0);
  }
  // A depth frame stamped t, 1.5 m everywhere.
  void make_image(double t, RosImage& image, RosCameraInfo& info) {
    DepthFrame f;
    f.intrinsics = small_camera();
    f.stamp_s = t;
    f.depth_m.assign(48, 1.5f);
    writer_.fill(f, "camera", image, info);
  }
  // Publishes state, info and image at t until `done` (stepping the input each time).
  template <class Done>
  bool publish_until(double t, RosImage& image, RosCameraInfo& info, Done&& done) {
    for (int i = 0; i < 300; ++i) {
      publish_state(t);
      (void)dds_write(info_, &info);
      (void)dds_write(image_, &image);
      for (int k = 0; k < 3; ++k) {
        step();
        if (done()) return true;
      }
    }
    return false;
  }
  DepthFramePtr pop_frame() {
    DepthFramePtr f;
    DepthFramePtr newest;
    while (sink_->frames.try_pop(f)) newest = f;
    return newest;
  }

  std::ostringstream log_;
  robot::RobotModelPtr robot_;
  std::shared_ptr<runtime::ExternalClock> clock_;
  std::shared_ptr<RobotLink> link_;
  std::unique_ptr<runtime::Graph> graph_;
  RobotInputComponent* input_ = nullptr;
  RobotCommandComponent* command_ = nullptr;
  Sink* sink_ = nullptr;
  Commander* commander_ = nullptr;
  std::unique_ptr<RobotIoParticipant> robot_dds_;
  dds_entity_t pose_ = 0, info_ = 0, image_ = 0, clock_writer_ = 0, trajectory_ = 0;
  Isometry3 T_W_B_ = Isometry3::Identity();
  std::string frame_ = "world";
  std::string name_ = "robot_input";
  DepthImageWriter writer_;
};

TEST_F(RobotLinkTest, PairsFramesWithTheStateAtTheirStampAndFollowsTheClock) {
  RosImage image;
  RosCameraInfo info;
  make_image(1.0, image, info);
  DepthFramePtr frame;
  ASSERT_TRUE(publish_until(1.0, image, info, [&] { return (frame = pop_frame()) != nullptr; }))
      << log_.str();
  EXPECT_DOUBLE_EQ(frame->stamp_s, 1.0);
  EXPECT_TRUE(frame->T_W_C.isApprox(
      robot_->camera_pose(robot::FreeFlyer::configuration_from_pose(T_W_B_)), 1e-9));
  EXPECT_FLOAT_EQ(frame->depth_at(3, 3), 1.5f);
  EXPECT_TRUE(clock_->started());
  EXPECT_DOUBLE_EQ(clock_->now_s(), 1.0);
  EXPECT_EQ(link_->stats().images_rejected, 0u);
  const auto s = sink_->state.read();
  ASSERT_NE(s.value, nullptr);
  EXPECT_DOUBLE_EQ(s.value->stamp_s, 1.0);
}

TEST_F(RobotLinkTest, BadImagesAndStatesAreDroppedCountedAndLoggedInOneLine) {
  RosImage image;
  RosCameraInfo info;
  make_image(1.0, image, info);
  ASSERT_TRUE(publish_until(1.0, image, info, [&] { return pop_frame() != nullptr; }));

  // A size that disagrees with the camera info.
  make_image(1.2, image, info);
  image.width = 4;
  image.step = 16;
  std::uint64_t before = link_->stats().images_rejected;
  ASSERT_TRUE(
      publish_until(1.2, image, info, [&] { return link_->stats().images_rejected > before; }));
  EXPECT_NE(log_.str().find("vantage_controller: depth image dropped: "), std::string::npos);

  // Another encoding.
  make_image(1.4, image, info);
  std::string rgb = "rgb8";
  image.encoding = rgb.data();
  before = link_->stats().images_rejected;
  ASSERT_TRUE(
      publish_until(1.4, image, info, [&] { return link_->stats().images_rejected > before; }));

  // A negative depth (the writer sends none: set in the message).
  DepthFrame f;
  f.intrinsics = small_camera();
  f.stamp_s = 1.6;
  f.depth_m.assign(48, 1.5f);
  writer_.fill(f, "camera", image, info);
  reinterpret_cast<float*>(image.data._buffer)[5] = -1.0f;
  before = link_->stats().images_rejected;
  ASSERT_TRUE(
      publish_until(1.6, image, info, [&] { return link_->stats().images_rejected > before; }));

  // NaN and infinities are REP 118's "no reading": the pixels, not the frame, are dropped.
  f.stamp_s = 1.8;
  f.depth_m.assign(48, 1.5f);
  writer_.fill(f, "camera", image, info);
  float* px = reinterpret_cast<float*>(image.data._buffer);
  px[0] = std::numeric_limits<float>::quiet_NaN();
  px[1] = std::numeric_limits<float>::infinity();
  px[2] = -std::numeric_limits<float>::infinity();
  DepthFramePtr frame;
  ASSERT_TRUE(publish_until(1.8, image, info, [&] { return (frame = pop_frame()) != nullptr; }));
  EXPECT_EQ(frame->depth_m[0], 0.0f);
  EXPECT_EQ(frame->depth_m[1], 0.0f);
  EXPECT_EQ(frame->depth_m[2], 0.0f);
  EXPECT_EQ(frame->depth_m[3], 1.5f);

  // A pose that is not finite.
  RosPoseStamped pose{};
  pose.header.stamp = to_ros_time(2.0);
  pose.header.frame_id = frame_.data();
  pose.pose = to_ros_pose(T_W_B_);
  pose.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t states_before = link_->stats().states_rejected;
  for (int i = 0; i < 300 && link_->stats().states_rejected == states_before; ++i) {
    ASSERT_GE(dds_write(pose_, &pose), 0);
    step();
  }
  EXPECT_GT(link_->stats().states_rejected, states_before);
  EXPECT_NE(log_.str().find("vantage_controller: robot state dropped: "), std::string::npos);

  // Every log line is one event.
  std::istringstream lines(log_.str());
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(line.rfind("vantage_controller: ", 0), 0u) << line;
}

// A robot that floods: ten samples per step, each sent twice, each batch shuffled. Every frame
// reaches mapping once and in time order; the repeats and late images are counted, out-of-order
// states rejected, and the link's buffers stay bounded (pending frames, the frame pool).
TEST_F(RobotLinkTest, RepeatedAndShuffledFloodsAreCountedAndStayBounded) {
  RosImage image;
  RosCameraInfo info;
  make_image(1.0, image, info);
  ASSERT_TRUE(publish_until(1.0, image, info, [&] { return pop_frame() != nullptr; }));
  std::mt19937 rng(3);
  std::vector<double> stamps_out;
  double last_stamp = 1.0;
  for (int batch = 0; batch < 40; ++batch) {
    std::vector<double> stamps;
    for (int i = 0; i < 10; ++i) stamps.push_back(1.0 + 0.01 * (batch * 10 + i + 1));
    std::shuffle(stamps.begin(), stamps.end(), rng);
    for (const double t : stamps) {
      for (int repeat = 0; repeat < 2; ++repeat) {
        publish_state(t);
        make_image(t, image, info);
        ASSERT_GE(dds_write(info_, &info), 0);
        ASSERT_GE(dds_write(image_, &image), 0);
      }
    }
    step();
    for (DepthFramePtr f; sink_->frames.try_pop(f);) {
      EXPECT_GT(f->stamp_s, last_stamp) << "a frame out of order or repeated reached mapping";
      last_stamp = f->stamp_s;
      stamps_out.push_back(f->stamp_s);
    }
    EXPECT_LE(link_->pooled_frames(), RobotLink::kMaxPooledFrames);
  }
  const RobotLinkStats& s = link_->stats();
  EXPECT_FALSE(stamps_out.empty());
  EXPECT_GT(s.images_out_of_order, 0u);
  EXPECT_GT(s.states_rejected, 0u);
  EXPECT_LE(s.frames_paired + s.images_out_of_order + s.images_rejected, s.images_received);
  // Drops are counted, not logged one by one: the log stays short.
  const std::string log = log_.str();
  EXPECT_LT(std::count(log.begin(), log.end(), '\n'), 60) << log;
}

TEST_F(RobotLinkTest, AFrameWithoutAStateAtItsStampIsDroppedAfterTheStaleTimeout) {
  RosImage image;
  RosCameraInfo info;
  make_image(1.0, image, info);
  ASSERT_TRUE(publish_until(1.0, image, info, [&] { return pop_frame() != nullptr; }));
  make_image(7.0, image, info);  // states stay near 1.0: this frame is from the future
  const std::uint64_t received = link_->stats().images_received;
  for (int i = 0; i < 300 && link_->stats().images_received == received; ++i) {
    (void)dds_write(image_, &image);
    step();
  }
  ASSERT_EQ(link_->stats().images_received, received + 1);
  const auto waiting = std::chrono::steady_clock::now();
  for (int i = 1; link_->stats().frames_unpaired == 0 &&
                  std::chrono::steady_clock::now() - waiting < std::chrono::seconds(2);
       ++i) {
    publish_state(1.0 + 0.001 * i);
    step();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(link_->stats().frames_unpaired, 1u);
  EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - waiting).count(),
            0.3 - 0.05)
      << "it waits the stale timeout for its state";
  EXPECT_NE(log_.str().find("depth frame at 7 s dropped: newer than the newest robot state"),
            std::string::npos)
      << log_.str();
}

TEST_F(RobotLinkTest, TheWatchdogHoldsWhenTheStreamsGoStaleAndResumesWhenTheyReturn) {
  RosImage image;
  RosCameraInfo info;
  make_image(1.0, image, info);
  ASSERT_TRUE(publish_until(1.0, image, info, [&] { return pop_frame() != nullptr; }));
  // Execution commands a move: a trajectory from the previous command to the new one.
  const robot::Configuration q0 = robot::FreeFlyer::configuration_from_pose(T_W_B_);
  robot::Configuration q1 = q0;
  q1[0] += 0.01;
  for (const robot::Configuration& q : {q0, q1}) {
    execution::RobotState s;
    s.configuration = q;
    s.stamp_s = 1.0;
    ASSERT_TRUE(commander_->out.try_push(std::move(s)));
    runtime::Context ctx = runtime::ContextAccess::make(name_, 1.0, false);
    EXPECT_TRUE(command_->step(ctx));
  }
  EXPECT_EQ(link_->stats().trajectories_sent, 2u);

  // Nothing arrives: within the stale timeout (0.3 s) the robot is held.
  const auto silent = std::chrono::steady_clock::now();
  while (!link_->holding() && std::chrono::steady_clock::now() - silent < std::chrono::seconds(3))
    step();
  ASSERT_TRUE(link_->holding());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - silent).count(),
            0.3 + 0.1);
  const auto o = sink_->override_input.read();
  ASSERT_NE(o.value, nullptr);
  EXPECT_TRUE(o.value->hold);
  EXPECT_NE(log_.str().find("holding the robot: no depth image for"), std::string::npos);
  // The hold trajectory: one point, where the robot was last measured.
  std::vector<PoseWaypoint> hold;
  for (int i = 0; i < 200 && hold.size() != 1; ++i) {
    take_each<RosMultiDofTrajectory>(trajectory_, [&](const RosMultiDofTrajectory& m) {
      ASSERT_EQ(decode_multidof_trajectory(m, hold), "");
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(hold.size(), 1u);
  EXPECT_TRUE(hold[0].T_W_B.isApprox(T_W_B_, 1e-9));
  // While held, execution's states send nothing.
  execution::RobotState s;
  s.configuration = q1;
  s.stamp_s = 1.2;
  ASSERT_TRUE(commander_->out.try_push(std::move(s)));
  runtime::Context ctx = runtime::ContextAccess::make(name_, 1.2, false);
  EXPECT_TRUE(command_->step(ctx));
  EXPECT_EQ(link_->stats().trajectories_sent, 3u) << "the hold only";

  // Data returns: resume, without a restart (the command is within the start tolerance).
  make_image(2.0, image, info);
  ASSERT_TRUE(publish_until(2.0, image, info, [&] { return !link_->holding(); }));
  const auto resumed = sink_->override_input.read();
  ASSERT_NE(resumed.value, nullptr);
  EXPECT_FALSE(resumed.value->hold);
  EXPECT_EQ(resumed.value->restart, 0u);
  EXPECT_NE(log_.str().find("resumed after holding"), std::string::npos);
  EXPECT_EQ(link_->stats().holds, 1u);
}

// A robot that does not follow (it refuses the trajectories, or is stuck): three states in a row
// off the command due at their stamp restart execution from where the robot is.
TEST_F(RobotLinkTest, ARobotOffItsCommandRestartsExecutionFromTheMeasuredState) {
  RosImage image;
  RosCameraInfo info;
  make_image(1.0, image, info);
  ASSERT_TRUE(publish_until(1.0, image, info, [&] { return pop_frame() != nullptr; }));
  robot::Configuration commanded = robot::FreeFlyer::configuration_from_pose(T_W_B_);
  commanded[0] += 0.2;  // where execution wants the robot from t = 1.0 on; it stays put
  execution::RobotState s;
  s.configuration = commanded;
  s.stamp_s = 1.0;
  ASSERT_TRUE(commander_->out.try_push(std::move(s)));
  for (int k = 1; k <= 3; ++k) {
    const double t = 1.0 + 0.2 * k;
    make_image(t, image, info);
    ASSERT_TRUE(publish_until(t, image, info, [&] { return pop_frame() != nullptr; }));
    const auto o = sink_->override_input.read();
    if (k < 3) {
      EXPECT_TRUE(o.value == nullptr || o.value->restart == 0) << "state " << k;
    }
  }
  const auto o = sink_->override_input.read();
  ASSERT_NE(o.value, nullptr);
  EXPECT_EQ(o.value->restart, 1u);
  EXPECT_FALSE(o.value->hold);
  EXPECT_TRUE(o.value->configuration.isApprox(robot::FreeFlyer::configuration_from_pose(T_W_B_)));
  EXPECT_EQ(link_->stats().restarts, 1u);
  EXPECT_NE(log_.str().find("me off its command"), std::string::npos) << log_.str();
}

// Once running, the robot I/O path allocates nothing on the heap per step (operator new is
// counted; Cyclone's own C allocations inside dds_take/dds_write are not ours to count): frames
// come from a pool, decoding swaps buffers, configurations are inline, rings are fixed.
TEST_F(RobotLinkTest, TheRobotIoPathAllocatesNothingPerStepOnceRunning) {
  RosImage image;
  RosCameraInfo info;
  execution::RobotState cmd;
  cmd.configuration = robot::FreeFlyer::configuration_from_pose(T_W_B_);
  std::uint64_t input_allocations = 0, command_allocations = 0, warm_up_allocations = 0;
  int frames = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = 1.0 + 0.2 * k;
    make_image(t, image, info);
    publish_state(t);
    (void)dds_write(info_, &info);
    (void)dds_write(image_, &image);
    cmd.stamp_s = t + 0.2;
    ASSERT_TRUE(commander_->out.try_push(execution::RobotState(cmd)));
    for (int i = 0; i < 5; ++i) {
      runtime::Context ctx = runtime::ContextAccess::make(name_, t, false);
      {
        vantage::testing::AllocationScope scope;
        (void)input_->step(ctx);
        (k >= 20 ? input_allocations : warm_up_allocations) += scope.allocations();
      }
      {
        vantage::testing::AllocationScope scope;
        (void)command_->step(ctx);
        if (k >= 20) command_allocations += scope.allocations();
      }
    }
    if (pop_frame() != nullptr) ++frames;  // mapping lets go of its frame
  }
  EXPECT_GE(frames, 50) << log_.str();
  EXPECT_GE(link_->stats().trajectories_sent, 50u);
  EXPECT_GT(warm_up_allocations, 0u) << "the counter counts (the pool grows at first)";
  EXPECT_EQ(input_allocations, 0u);
  EXPECT_EQ(command_allocations, 0u);
}

}  // namespace
}  // namespace vantage::robot_io
