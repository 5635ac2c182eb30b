#include "vantage/robot_io/state_buffer.hpp"

#include <cmath>
#include <stdexcept>

namespace vantage::robot_io {

std::string_view to_string(StateLookup result) {
  switch (result) {
    case StateLookup::kOk:
      return "ok";
    case StateLookup::kEmpty:
      return "no robot state yet";
    case StateLookup::kTooOld:
      return "older than the robot states kept";
    case StateLookup::kFromTheFuture:
      return "newer than the newest robot state";
    case StateLookup::kGap:
      return "in a gap of the robot state stream";
  }
  return "?";
}

StateBuffer::StateBuffer(robot::RobotModelPtr robot, const StateBufferConfig& config)
    : robot_(std::move(robot)), config_(config) {
  if (!robot_) throw std::invalid_argument("StateBuffer: no robot model");
  if (config_.capacity < 2) throw std::invalid_argument("StateBuffer: capacity: expected >= 2");
  if (!(config_.max_gap_s > 0.0) || !std::isfinite(config_.max_gap_s))
    throw std::invalid_argument("StateBuffer: max_gap_s: expected a time > 0 (s)");
  if (!(config_.max_extrapolation_s >= 0.0) || !std::isfinite(config_.max_extrapolation_s))
    throw std::invalid_argument("StateBuffer: max_extrapolation_s: expected a time >= 0 (s)");
  stamps_.assign(config_.capacity, 0.0);
  states_.assign(config_.capacity, robot::Configuration::Zero(robot_->configuration_size()));
}

bool StateBuffer::push(double stamp_s, const robot::Configuration& q) {
  if (!std::isfinite(stamp_s) || (size_ > 0 && !(stamp_s > newest_stamp_s())) ||
      !robot_->is_valid(q)) {
    ++stats_.rejected;
    return false;
  }
  std::size_t slot;
  if (size_ < stamps_.size()) {
    slot = index(size_);
    ++size_;
  } else {  // full: the oldest goes
    slot = head_;
    head_ = (head_ + 1) % stamps_.size();
  }
  stamps_[slot] = stamp_s;
  states_[slot] = q;  // the same size: no allocation
  ++stats_.pushed;
  return true;
}

StateLookup StateBuffer::lookup(double stamp_s, robot::Configuration& out) {
  if (size_ == 0) return StateLookup::kEmpty;
  const double oldest = stamps_[head_], newest = newest_stamp_s();
  if (!(stamp_s >= oldest)) {  // NaN too
    ++stats_.too_old;
    return StateLookup::kTooOld;
  }
  if (stamp_s >= newest) {
    if (stamp_s - newest > config_.max_extrapolation_s) {
      ++stats_.from_the_future;
      return StateLookup::kFromTheFuture;
    }
    out = states_[index(size_ - 1)];
    ++stats_.lookups_ok;
    return StateLookup::kOk;
  }
  // The last state at or before stamp_s: binary search over the ring's order.
  std::size_t lo = 0, hi = size_ - 1;  // stamps_[index(lo)] <= stamp_s < stamps_[index(hi)]
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    (stamps_[index(mid)] <= stamp_s ? lo : hi) = mid;
  }
  const double t0 = stamps_[index(lo)], t1 = stamps_[index(hi)];
  if (t1 - t0 > config_.max_gap_s) {
    ++stats_.gaps;
    return StateLookup::kGap;
  }
  out = robot_->interpolate(states_[index(lo)], states_[index(hi)], (stamp_s - t0) / (t1 - t0));
  ++stats_.lookups_ok;
  return StateLookup::kOk;
}

}  // namespace vantage::robot_io
