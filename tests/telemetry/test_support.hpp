// Shared by the telemetry tests: the loopback profile, a DDS domain per test process, and sample
// values that exercise exact round-trips.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "vantage/telemetry/samples.hpp"

namespace vantage::telemetry::testing {

inline std::string loopback_uri() {
  return std::string("file://") + VANTAGE_SOURCE_DIR + "/config/dds/loopback.xml";
}

// Points CYCLONEDDS_URI at config/dds/loopback.xml (no network needed).
inline void use_loopback_profile() {
  ::setenv("CYCLONEDDS_URI", loopback_uri().c_str(), 1);
}

// A domain for this process (1 .. 115), so that test processes running in parallel do not see
// each other's samples; `second` gives another one (117 .. 231) for tests that need a fresh
// domain.
inline int test_domain(bool second = false) {
  const int base = 1 + static_cast<int>(::getpid() % 115);
  return second ? base + 116 : base;
}

// A per-process tag stored in the samples, so that a stray sample from another process on the same
// domain is never mistaken for ours.
inline std::uint64_t nonce() {
  return static_cast<std::uint64_t>(::getpid()) * 1000003u;
}

inline CameraPoseSample camera_pose(std::uint64_t k = 0) {
  return {0.1 + 1e-9 * static_cast<double>(k),
          nonce() + k,
          1.0 / 3.0,
          -2.5e-7,
          1e300,
          0.7071067811865476,
          0.0,
          -0.7071067811865475,
          1e-310};
}

inline MapStatsSample map_stats(std::uint64_t k = 0) {
  MapStatsSample s;
  s.stamp_s = 12.345678901234567;
  s.iteration = nonce() + k;
  s.observed_voxels = 123456789012345ull;
  s.allocated_blocks = 42;
  s.surface_triangles = 0xFFFFFFFFFFFFFFFFull;
  s.frontier_triangles = 7;
  s.surface_coverage = 0.123456789;
  s.free_space_completeness = 0.987654321;
  return s;
}

inline ViewSelectionStatsSample view_selection(std::uint64_t k = 0) {
  ViewSelectionStatsSample s;
  s.stamp_s = 3.0;
  s.updates = nonce() + k;
  s.targets_tried = 100;
  s.rejected_reachability = 1;
  s.rejected_collision = 2;
  s.rejected_visibility = 3;
  s.rejected_measurability = 4;
  s.plans_tried = 5;
  s.plans_succeeded = 4;
  s.last_update_duration_s = 0.0123;
  s.has_target = true;
  s.target_x = -1.25;
  s.target_y = 0.5;
  s.target_z = 1.75;
  return s;
}

inline ComponentTimingSample component_timing(const char* name, std::uint64_t k = 0) {
  ComponentTimingSample s;
  s.component = name;
  s.stamp_s = 4.5;
  s.steps = nonce() + k;
  s.mean_step_s = 1.5e-3;
  s.p99_step_s = 4.25e-3;
  s.max_step_s = 9.875e-3;
  s.overruns = 3;
  s.ring_drops = 11;
  s.deadline_misses = 13;
  return s;
}

inline ObjectStatsSample object_stats(std::uint64_t k = 0) {
  ObjectStatsSample s;
  s.stamp_s = 7.125;
  s.frames = nonce() + k;
  s.map_iteration = 311;
  s.objects = 2;
  s.objects_complete = 1;
  s.object_frontier_triangles = 37;
  s.object_area_m2 = 0.0625;
  s.likely_changed_triangles = 4242;
  s.near_changed_frontier = -1;  // signed: -1 means no update yet
  s.added_pixels = 1234;
  s.removed_pixels = 56;
  s.evidence_pixels = 300000;
  s.detect_s = 4.5e-3;
  s.fuse_s = 2.25e-3;
  s.segment_s = 6.75e-3;
  return s;
}

inline RunSummarySample run_summary() {
  RunSummarySample s;
  s.config = "simenv1_free_flyer \"quoted\"\\ " + std::to_string(nonce());
  s.iterations = nonce();
  s.runtime_virtual_s = 61.25;
  s.runtime_wall_s = 12.000000000000002;
  s.distance_traveled_m = 3.14159;
  s.distance_traveled_me = 4.5;
  s.view_targets = 17;
  s.planning_success_rate = 0.85;
  s.avg_update_time_s = 0.25;
  s.surface_coverage = 0.9;
  s.free_space_completeness = 0.8;
  s.frontier_triangles_remaining = 0;
  s.terminated_because = "no_frontier_left";
  return s;
}

inline double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace vantage::telemetry::testing
