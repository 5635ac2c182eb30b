#include "vantage/robot_io/state_buffer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "vantage/robot/free_flyer.hpp"

namespace vantage::robot_io {
namespace {

std::shared_ptr<const robot::FreeFlyer> free_flyer() {
  return std::make_shared<const robot::FreeFlyer>(
      robot::FreeFlyerConfig{Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}, 0.1});
}

robot::Configuration at(double x, double yaw) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = Vec3(x, 0.0, 1.0);
  return robot::FreeFlyer::configuration_from_pose(T);
}

TEST(StateBuffer, InterpolatesBetweenTheStatesAroundAFrame) {
  const auto robot = free_flyer();
  StateBuffer states(robot, {.capacity = 8, .max_gap_s = 0.1});
  ASSERT_TRUE(states.push(1.00, at(0.0, 0.0)));
  ASSERT_TRUE(states.push(1.05, at(0.1, 0.2)));
  ASSERT_TRUE(states.push(1.10, at(0.2, 0.4)));
  robot::Configuration q;
  ASSERT_EQ(states.lookup(1.075, q), StateLookup::kOk);
  // Half-way between the second and third: lerp of the position, slerp of the yaw.
  const Isometry3 T = robot->camera_body_pose(q);
  EXPECT_NEAR(T.translation().x(), 0.15, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle(), 0.3, 1e-9);
  ASSERT_EQ(states.lookup(1.0, q), StateLookup::kOk);  // the oldest state itself
  EXPECT_TRUE(q.isApprox(at(0.0, 0.0)));
  ASSERT_EQ(states.lookup(1.10, q), StateLookup::kOk);  // the newest
  EXPECT_TRUE(q.isApprox(at(0.2, 0.4)));
  EXPECT_EQ(states.stats().lookups_ok, 3u);
}

TEST(StateBuffer, FramesOutsideTheHistoryOrInAGapAreNotPaired) {
  StateBuffer states(free_flyer(), {.capacity = 3, .max_gap_s = 0.1, .max_extrapolation_s = 0.01});
  robot::Configuration q = at(9.0, 0.0), untouched = q;
  EXPECT_EQ(states.lookup(1.0, q), StateLookup::kEmpty);
  states.push(1.0, at(0.0, 0.0));
  states.push(1.05, at(0.1, 0.0));
  states.push(1.5, at(0.2, 0.0));  // the stream stalled for 0.45 s
  EXPECT_EQ(states.lookup(0.9, q), StateLookup::kTooOld);
  EXPECT_EQ(states.lookup(1.2, q), StateLookup::kGap);
  EXPECT_EQ(states.lookup(1.52, q), StateLookup::kFromTheFuture);
  EXPECT_EQ(states.lookup(std::nan(""), q), StateLookup::kTooOld);
  EXPECT_EQ(q, untouched);
  EXPECT_EQ(states.lookup(1.505, q), StateLookup::kOk);  // within max_extrapolation_s
  EXPECT_TRUE(q.isApprox(at(0.2, 0.0)));
  // Full: the oldest state goes.
  states.push(1.55, at(0.3, 0.0));
  EXPECT_EQ(states.size(), 3u);
  EXPECT_EQ(states.lookup(1.02, q), StateLookup::kTooOld);
  const StateBufferStats& s = states.stats();
  EXPECT_EQ(s.too_old, 3u);
  EXPECT_EQ(s.gaps, 1u);
  EXPECT_EQ(s.from_the_future, 1u);
  EXPECT_EQ(to_string(StateLookup::kGap), "in a gap of the robot state stream");
}

TEST(StateBuffer, RejectsStatesOutOfOrderOrInvalid) {
  StateBuffer states(free_flyer(), {});
  EXPECT_TRUE(states.push(2.0, at(0.0, 0.0)));
  EXPECT_FALSE(states.push(2.0, at(0.1, 0.0)));  // not after the newest
  EXPECT_FALSE(states.push(1.0, at(0.1, 0.0)));
  EXPECT_FALSE(states.push(std::nan(""), at(0.1, 0.0)));
  robot::Configuration bad = at(0.1, 0.0);
  bad[0] = std::nan("");
  EXPECT_FALSE(states.push(3.0, bad));
  EXPECT_FALSE(states.push(3.0, robot::Configuration::Zero(3)));  // wrong size
  EXPECT_EQ(states.stats().rejected, 5u);
  EXPECT_EQ(states.size(), 1u);
  EXPECT_THROW(StateBuffer(free_flyer(), {.capacity = 1}), std::invalid_argument);
  EXPECT_THROW(StateBuffer(free_flyer(), {.max_gap_s = 0.0}), std::invalid_argument);
  EXPECT_THROW(StateBuffer(nullptr, {}), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::robot_io
