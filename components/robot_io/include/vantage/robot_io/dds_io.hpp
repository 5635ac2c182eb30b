// The DDS side of robot I/O: a participant and endpoints on ROS 2 topics ("rt/" + name) with
// the QoS robot streams need: sensor streams (depth, camera info, state, clock) best-effort,
// keep-last (ROS 2's sensor-data profile); trajectories reliable, keep-last 1 (a command must
// arrive, and only the newest matters).
// Thread safety: DDS entities may be used from any thread; take_newest from one thread per
// reader.
#pragma once

#include <dds/dds.h>

#include <string>

#include "vantage/telemetry/dds_participant.hpp"

namespace vantage::robot_io {

enum class Delivery : std::uint8_t { kBestEffort, kReliable };

class RobotIoParticipant {
 public:
  // Throws std::runtime_error "robot io: cannot start DDS (domain N): ..." (one line).
  explicit RobotIoParticipant(int domain_id);

  // Endpoints on rt/<ros_name> (deleted with the participant). Throw as the constructor.
  dds_entity_t make_writer(const std::string& ros_name, const dds_topic_descriptor_t& type,
                           Delivery delivery);
  dds_entity_t make_reader(const std::string& ros_name, const dds_topic_descriptor_t& type,
                           Delivery delivery, int depth = 1);

  dds_entity_t get() const { return participant_.get(); }
  int domain_id() const { return domain_id_; }

 private:
  dds_entity_t make_topic(const std::string& ros_name, const dds_topic_descriptor_t& type);

  int domain_id_;
  telemetry::DdsEntity participant_;
};

// Takes every sample waiting on `reader` and calls f(const T&) for the newest valid one.
// Returns whether there was one.
template <class T, class F>
bool take_newest(dds_entity_t reader, F&& f) {
  constexpr int kBatch = 16;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  bool any = false;
  while (true) {
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    int newest = -1;
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) newest = i;
    }
    if (newest >= 0) {
      f(*static_cast<const T*>(samples[newest]));
      any = true;
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) break;
  }
  return any;
}

// Takes every sample waiting on `reader` and calls f(const T&) for each valid one, oldest first.
// Returns how many there were.
template <class T, class F>
int take_each(dds_entity_t reader, F&& f) {
  constexpr int kBatch = 16;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  int count = 0;
  while (true) {
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      f(*static_cast<const T*>(samples[i]));
      ++count;
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) break;
  }
  return count;
}

}  // namespace vantage::robot_io
