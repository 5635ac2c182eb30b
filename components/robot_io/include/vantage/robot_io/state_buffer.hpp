// StateBuffer: a bounded history of the robot's stamped configurations, so that each depth frame
// that arrives over DDS is paired with the robot state at the frame's stamp (issue 15: a robot's
// camera and its joint encoders or pose estimate are separate streams with their own clocks and
// rates). Between two kept states the configuration is the robot model's own interpolation
// (lerp + slerp for the free-flyer, joint-space lerp for an arm).
//
//   StateBuffer states(robot, {.capacity = 256, .max_gap_s = 0.1});
//   states.push(state_stamp_s, q);                  // every robot state received, in order
//   if (states.lookup(frame.stamp_s, q_at_frame) == StateLookup::kOk) ...  // else drop, count
//
// Storage is allocated once: push() allocates nothing (configurations of the model's size are
// copied into preallocated slots); lookup() allocates the configuration the model interpolates.
// Thread safety: one thread at a time (the robot I/O component's).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "vantage/robot/robot_model.hpp"

namespace vantage::robot_io {

struct StateBufferConfig {
  std::size_t capacity = 256;  // states kept (the oldest is dropped), >= 2
  // Frames between two states farther apart than this (s) are not paired: the robot may have
  // done anything in between (a stream that stalled).
  double max_gap_s = 0.1;
  // A frame at most this much (s) after the newest state takes that state (a camera whose
  // stamps run a little ahead of the state stream's); 0: none.
  double max_extrapolation_s = 0.0;
};

enum class StateLookup : std::uint8_t {
  kOk,             // `out` holds the state at the stamp
  kEmpty,          // no state received yet
  kTooOld,         // before the oldest state kept
  kFromTheFuture,  // after the newest state (+ max_extrapolation_s)
  kGap,            // between two states more than max_gap_s apart
};
std::string_view to_string(StateLookup result);

struct StateBufferStats {
  std::uint64_t pushed = 0;
  std::uint64_t rejected = 0;  // out of order (stamp not after the newest), invalid, not finite
  std::uint64_t lookups_ok = 0, too_old = 0, from_the_future = 0, gaps = 0;
};

class StateBuffer {
 public:
  // Throws std::invalid_argument for a null robot, capacity < 2 or a negative/NaN time.
  StateBuffer(robot::RobotModelPtr robot, const StateBufferConfig& config);

  // Appends a state. Returns false (and counts it) when the stamp is not finite or not after the
  // newest state's, or when q is not a valid configuration of the robot.
  bool push(double stamp_s, const robot::Configuration& q);
  // The configuration at stamp_s (see StateLookup); `out` is written only on kOk.
  StateLookup lookup(double stamp_s, robot::Configuration& out);

  std::size_t size() const { return size_; }
  // Forgets every state (a change of time base); the counters stay.
  void clear() {
    head_ = 0;
    size_ = 0;
  }
  // Stamp of the newest state; only when size() > 0.
  double newest_stamp_s() const { return stamps_[index(size_ - 1)]; }
  const StateBufferStats& stats() const { return stats_; }

 private:
  // Slot of the i-th oldest state.
  std::size_t index(std::size_t i) const { return (head_ + i) % stamps_.size(); }

  robot::RobotModelPtr robot_;
  StateBufferConfig config_;
  std::vector<double> stamps_;
  std::vector<robot::Configuration> states_;
  std::size_t head_ = 0;  // slot of the oldest state
  std::size_t size_ = 0;
  StateBufferStats stats_;
};

}  // namespace vantage::robot_io
