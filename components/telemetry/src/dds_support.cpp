#include "dds_support.hpp"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace vantage::telemetry::detail {

namespace {
std::atomic<std::uint64_t> g_participants_created{0};

// Copies into a fixed char array, truncating, always terminated.
template <std::size_t N>
void copy_chars(char (&dst)[N], std::string_view src) {
  const std::size_t n = std::min(src.size(), N - 1);
  std::memcpy(dst, src.data(), n);
  std::memset(dst + n, 0, N - n);
}
}  // namespace

void count_participant() {
  g_participants_created.fetch_add(1, std::memory_order_relaxed);
}
std::uint64_t participants_created_count() {
  return g_participants_created.load(std::memory_order_relaxed);
}

}  // namespace vantage::telemetry::detail

namespace vantage::telemetry {

DdsEntity& DdsEntity::operator=(DdsEntity&& o) noexcept {
  if (this != &o) {
    reset();
    e_ = o.e_;
    o.e_ = 0;
  }
  return *this;
}

void DdsEntity::reset() noexcept {
  if (e_ > 0) dds_delete(e_);
  e_ = 0;
}

void throw_start_error(std::string_view who, int domain_id, const std::string& what,
                       dds_return_t rc) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  std::string reason = what + " failed: " + dds_strretcode(rc);
  reason += uri != nullptr ? std::string(" (CYCLONEDDS_URI=") + uri + ")"
                           : std::string(" (CYCLONEDDS_URI not set)");
  for (char& c : reason) {
    if (c == '\n' || c == '\r') c = ' ';  // one line, whatever the URI holds
  }
  throw std::runtime_error(std::string(who) + ": cannot start DDS (domain " +
                           std::to_string(domain_id) + "): " + reason);
}

DdsEntity create_participant(int domain_id, std::string_view who) {
  const dds_entity_t p =
      dds_create_participant(static_cast<dds_domainid_t>(domain_id), nullptr, nullptr);
  if (p < 0) throw_start_error(who, domain_id, "dds_create_participant", p);
  return DdsEntity(p);
}

}  // namespace vantage::telemetry

namespace vantage::telemetry::detail {

DdsEntity create_participant(int domain_id) {
  DdsEntity p = telemetry::create_participant(domain_id, "telemetry");
  count_participant();
  return p;
}

const dds_topic_descriptor_t* descriptor(Topic topic) {
  switch (topic) {
    case Topic::kCameraPose:
      return &vantage_CameraPose_desc;
    case Topic::kMapStats:
      return &vantage_MapStats_desc;
    case Topic::kViewSelectionStats:
      return &vantage_ViewSelectionStats_desc;
    case Topic::kComponentTiming:
      return &vantage_ComponentTiming_desc;
    case Topic::kObjectStats:
      return &vantage_ObjectStats_desc;
    case Topic::kRunSummary:
      return &vantage_RunSummary_desc;
  }
  return nullptr;
}

dds_qos_t* writer_qos(Topic topic) {
  dds_qos_t* qos = dds_create_qos();
  if (topic == Topic::kRunSummary) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  }
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  return qos;
}

dds_qos_t* reader_qos(Topic topic, int reader_depth) {
  dds_qos_t* qos = dds_create_qos();
  if (topic == Topic::kRunSummary) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, reader_depth);
  }
  return qos;
}

void to_dds(const CameraPoseSample& s, vantage_CameraPose& d) {
  d.stamp_s = s.stamp_s;
  d.iteration = s.iteration;
  d.x = s.x;
  d.y = s.y;
  d.z = s.z;
  d.qw = s.qw;
  d.qx = s.qx;
  d.qy = s.qy;
  d.qz = s.qz;
}

void to_dds(const MapStatsSample& s, vantage_MapStats& d) {
  d.stamp_s = s.stamp_s;
  d.iteration = s.iteration;
  d.observed_voxels = s.observed_voxels;
  d.allocated_blocks = s.allocated_blocks;
  d.surface_triangles = s.surface_triangles;
  d.frontier_triangles = s.frontier_triangles;
  d.surface_coverage = s.surface_coverage;
  d.free_space_completeness = s.free_space_completeness;
}

void to_dds(const ViewSelectionStatsSample& s, vantage_ViewSelectionStats& d) {
  d.stamp_s = s.stamp_s;
  d.updates = s.updates;
  d.targets_tried = s.targets_tried;
  d.rejected_reachability = s.rejected_reachability;
  d.rejected_collision = s.rejected_collision;
  d.rejected_visibility = s.rejected_visibility;
  d.rejected_measurability = s.rejected_measurability;
  d.plans_tried = s.plans_tried;
  d.plans_succeeded = s.plans_succeeded;
  d.last_update_duration_s = s.last_update_duration_s;
  d.has_target = s.has_target;
  d.target_x = s.target_x;
  d.target_y = s.target_y;
  d.target_z = s.target_z;
}

void to_dds(const ComponentTimingSample& s, vantage_ComponentTiming& d) {
  copy_chars(d.component, s.component.view());
  d.stamp_s = s.stamp_s;
  d.steps = s.steps;
  d.mean_step_s = s.mean_step_s;
  d.p99_step_s = s.p99_step_s;
  d.max_step_s = s.max_step_s;
  d.overruns = s.overruns;
  d.ring_drops = s.ring_drops;
  d.deadline_misses = s.deadline_misses;
}

void to_dds(const ObjectStatsSample& s, vantage_ObjectStats& d) {
  d.stamp_s = s.stamp_s;
  d.frames = s.frames;
  d.map_iteration = s.map_iteration;
  d.objects = s.objects;
  d.objects_complete = s.objects_complete;
  d.object_frontier_triangles = s.object_frontier_triangles;
  d.object_area_m2 = s.object_area_m2;
  d.likely_changed_triangles = s.likely_changed_triangles;
  d.near_changed_frontier = s.near_changed_frontier;
  d.added_pixels = s.added_pixels;
  d.removed_pixels = s.removed_pixels;
  d.evidence_pixels = s.evidence_pixels;
  d.detect_s = s.detect_s;
  d.fuse_s = s.fuse_s;
  d.segment_s = s.segment_s;
}

void to_dds(const RunSummarySample& s, vantage_RunSummary& d) {
  // The idlc type holds char*; dds_write only reads through them.
  d.config = const_cast<char*>(s.config.c_str());
  d.iterations = s.iterations;
  d.runtime_virtual_s = s.runtime_virtual_s;
  d.runtime_wall_s = s.runtime_wall_s;
  d.distance_traveled_m = s.distance_traveled_m;
  d.distance_traveled_me = s.distance_traveled_me;
  d.view_targets = s.view_targets;
  d.planning_success_rate = s.planning_success_rate;
  d.avg_update_time_s = s.avg_update_time_s;
  d.surface_coverage = s.surface_coverage;
  d.free_space_completeness = s.free_space_completeness;
  d.frontier_triangles_remaining = s.frontier_triangles_remaining;
  d.terminated_because = const_cast<char*>(s.terminated_because.c_str());
  d.metrics_json = const_cast<char*>(s.metrics_json.c_str());
}

CameraPoseSample from_dds(const vantage_CameraPose& d) {
  return {d.stamp_s, d.iteration, d.x, d.y, d.z, d.qw, d.qx, d.qy, d.qz};
}

MapStatsSample from_dds(const vantage_MapStats& d) {
  MapStatsSample s;
  s.stamp_s = d.stamp_s;
  s.iteration = d.iteration;
  s.observed_voxels = d.observed_voxels;
  s.allocated_blocks = d.allocated_blocks;
  s.surface_triangles = d.surface_triangles;
  s.frontier_triangles = d.frontier_triangles;
  s.surface_coverage = d.surface_coverage;
  s.free_space_completeness = d.free_space_completeness;
  return s;
}

ViewSelectionStatsSample from_dds(const vantage_ViewSelectionStats& d) {
  ViewSelectionStatsSample s;
  s.stamp_s = d.stamp_s;
  s.updates = d.updates;
  s.targets_tried = d.targets_tried;
  s.rejected_reachability = d.rejected_reachability;
  s.rejected_collision = d.rejected_collision;
  s.rejected_visibility = d.rejected_visibility;
  s.rejected_measurability = d.rejected_measurability;
  s.plans_tried = d.plans_tried;
  s.plans_succeeded = d.plans_succeeded;
  s.last_update_duration_s = d.last_update_duration_s;
  s.has_target = d.has_target;
  s.target_x = d.target_x;
  s.target_y = d.target_y;
  s.target_z = d.target_z;
  return s;
}

ComponentTimingSample from_dds(const vantage_ComponentTiming& d) {
  ComponentTimingSample s;
  s.component.assign(std::string_view(d.component, strnlen(d.component, sizeof(d.component))));
  s.stamp_s = d.stamp_s;
  s.steps = d.steps;
  s.mean_step_s = d.mean_step_s;
  s.p99_step_s = d.p99_step_s;
  s.max_step_s = d.max_step_s;
  s.overruns = d.overruns;
  s.ring_drops = d.ring_drops;
  s.deadline_misses = d.deadline_misses;
  return s;
}

ObjectStatsSample from_dds(const vantage_ObjectStats& d) {
  ObjectStatsSample s;
  s.stamp_s = d.stamp_s;
  s.frames = d.frames;
  s.map_iteration = d.map_iteration;
  s.objects = d.objects;
  s.objects_complete = d.objects_complete;
  s.object_frontier_triangles = d.object_frontier_triangles;
  s.object_area_m2 = d.object_area_m2;
  s.likely_changed_triangles = d.likely_changed_triangles;
  s.near_changed_frontier = d.near_changed_frontier;
  s.added_pixels = d.added_pixels;
  s.removed_pixels = d.removed_pixels;
  s.evidence_pixels = d.evidence_pixels;
  s.detect_s = d.detect_s;
  s.fuse_s = d.fuse_s;
  s.segment_s = d.segment_s;
  return s;
}

RunSummarySample from_dds(const vantage_RunSummary& d) {
  RunSummarySample s;
  s.config = d.config != nullptr ? d.config : "";
  s.iterations = d.iterations;
  s.runtime_virtual_s = d.runtime_virtual_s;
  s.runtime_wall_s = d.runtime_wall_s;
  s.distance_traveled_m = d.distance_traveled_m;
  s.distance_traveled_me = d.distance_traveled_me;
  s.view_targets = d.view_targets;
  s.planning_success_rate = d.planning_success_rate;
  s.avg_update_time_s = d.avg_update_time_s;
  s.surface_coverage = d.surface_coverage;
  s.free_space_completeness = d.free_space_completeness;
  s.frontier_triangles_remaining = d.frontier_triangles_remaining;
  s.terminated_because = d.terminated_because != nullptr ? d.terminated_because : "";
  s.metrics_json = d.metrics_json != nullptr ? d.metrics_json : "";
  return s;
}

}  // namespace vantage::telemetry::detail
