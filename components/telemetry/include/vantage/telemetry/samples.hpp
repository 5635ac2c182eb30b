// Plain C++ telemetry samples, one per DDS topic (components/telemetry/vantage.idl). Components
// fill these and hand them to a Reporter; no DDS type appears here, so a component never includes
// DDS headers. Units are in the field names (_s seconds, _m meters, _me meter-equivalents).
// Stamps are the run's clock: virtual seconds (stepped executor) or wall seconds since start
// (threaded executor).
//
// Every sample that travels through a report ring (all but RunSummarySample) is trivially
// copyable, so a report never allocates.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include "vantage/common/geometry.hpp"

namespace vantage::telemetry {

// DDS topic names.
inline constexpr const char* kCameraPoseTopic = "vantage/camera_pose";
inline constexpr const char* kMapStatsTopic = "vantage/map_stats";
inline constexpr const char* kViewSelectionStatsTopic = "vantage/view_selection_stats";
inline constexpr const char* kComponentTimingTopic = "vantage/component_timing";
inline constexpr const char* kObjectStatsTopic = "vantage/object_stats";
inline constexpr const char* kRunSummaryTopic = "vantage/run_summary";

// The camera pose T_W_C (camera frame -> world frame).
struct CameraPoseSample {
  double stamp_s = 0.0;
  std::uint64_t iteration = 0;                    // mapping iteration
  double x = 0.0, y = 0.0, z = 0.0;               // camera position in the world frame, m
  double qw = 1.0, qx = 0.0, qy = 0.0, qz = 0.0;  // orientation, unit quaternion

  // From a pose; the quaternion is taken from the rotation part (normalized).
  static CameraPoseSample from_pose(double stamp_s, std::uint64_t iteration,
                                    const Isometry3& T_W_C) {
    const Quat q(T_W_C.rotation());
    const Vec3 t = T_W_C.translation();
    return {stamp_s, iteration, t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()};
  }

  friend bool operator==(const CameraPoseSample&, const CameraPoseSample&) = default;
};

// The map after an integration.
struct MapStatsSample {
  double stamp_s = 0.0;
  std::uint64_t iteration = 0;
  std::uint64_t observed_voxels = 0;   // voxels with weight > 0 or known free
  std::uint64_t allocated_blocks = 0;  // 8^3 voxel blocks in the hash map
  std::uint64_t surface_triangles = 0;
  std::uint64_t frontier_triangles = 0;
  double surface_coverage = std::numeric_limits<double>::quiet_NaN();         // [0, 1] or NaN
  double free_space_completeness = std::numeric_limits<double>::quiet_NaN();  // [0, 1] or NaN

  friend bool operator==(const MapStatsSample&, const MapStatsSample&) = default;
};

// Counters of the view-selection component since the start of the run.
struct ViewSelectionStatsSample {
  double stamp_s = 0.0;
  std::uint64_t updates = 0;
  std::uint64_t targets_tried = 0;
  std::uint64_t rejected_reachability = 0;
  std::uint64_t rejected_collision = 0;
  std::uint64_t rejected_visibility = 0;
  std::uint64_t rejected_measurability = 0;
  std::uint64_t plans_tried = 0;
  std::uint64_t plans_succeeded = 0;
  double last_update_duration_s = 0.0;
  bool has_target = false;
  double target_x = 0.0, target_y = 0.0, target_z = 0.0;  // current target (world frame), m

  friend bool operator==(const ViewSelectionStatsSample&,
                         const ViewSelectionStatsSample&) = default;
};

// A component name stored inline (no allocation): at most kMaxLength bytes, longer names are
// truncated. Matches the IDL's string<63>.
class ComponentName {
 public:
  static constexpr std::size_t kMaxLength = 63;
  ComponentName() = default;
  ComponentName(std::string_view name) { assign(name); }  // NOLINT: implicit on purpose
  ComponentName(const char* name) : ComponentName(std::string_view(name)) {}  // NOLINT
  void assign(std::string_view name) {
    const std::size_t n = std::min(name.size(), kMaxLength);
    std::memcpy(chars_.data(), name.data(), n);
    std::fill(chars_.begin() + static_cast<std::ptrdiff_t>(n), chars_.end(), '\0');
  }
  std::string_view view() const { return std::string_view(chars_.data()); }
  const char* c_str() const { return chars_.data(); }
  friend bool operator==(const ComponentName& a, const ComponentName& b) {
    return a.view() == b.view();
  }

 private:
  std::array<char, kMaxLength + 1> chars_{};
};

// Step timing of one component (one DDS instance per component name).
struct ComponentTimingSample {
  ComponentName component;
  double stamp_s = 0.0;
  std::uint64_t steps = 0;
  double mean_step_s = 0.0;
  double p99_step_s = 0.0;
  double max_step_s = 0.0;
  std::uint64_t overruns = 0;         // steps that ran past their period (threaded executor)
  std::uint64_t ring_drops = 0;       // items dropped or rejected on the component's input rings
  std::uint64_t deadline_misses = 0;  // steps longer than the component's deadline_s

  friend bool operator==(const ComponentTimingSample&, const ComponentTimingSample&) = default;
};

// Object modeling after a frame (runs with change detection on). Durations are wall seconds.
struct ObjectStatsSample {
  double stamp_s = 0.0;
  std::uint64_t frames = 0;                     // frames fused in the change grid
  std::uint64_t map_iteration = 0;              // mapping iteration of the segmented map
  std::uint64_t objects = 0;                    // object hypotheses
  std::uint64_t objects_complete = 0;           // objects no frontier triangle borders
  std::uint64_t object_frontier_triangles = 0;  // frontier triangles bordering objects, summed
  double object_area_m2 = 0.0;                  // surface area of the objects, summed
  std::uint64_t likely_changed_triangles = 0;   // map mesh triangles with p_added > threshold
  // View selection's frontier triangles within near_changed_distance_m (geodesic) of a
  // likely-changed triangle (the paper's §7.3 score); -1 before its first update.
  std::int64_t near_changed_frontier = -1;
  std::uint64_t added_pixels = 0;     // last frame: pixels with p_added > 0.5
  std::uint64_t removed_pixels = 0;   // last frame: pixels with p_removed > 0.5
  std::uint64_t evidence_pixels = 0;  // last frame: pixels the background explains
  double detect_s = 0.0;              // last frame: change detection
  double fuse_s = 0.0;                // last frame: fusion in the change grid
  double segment_s = 0.0;             // last frame: re-meshing and segmentation

  friend bool operator==(const ObjectStatsSample&, const ObjectStatsSample&) = default;
};

// The fields of metrics.json, published once at the end of a run. Field names are the
// metrics.json keys; `vantage telemetry --format jsonl` prints them under the same names.
struct RunSummarySample {
  std::string config;  // experiment / config name
  std::uint64_t iterations = 0;
  double runtime_virtual_s = 0.0;
  double runtime_wall_s = 0.0;
  double distance_traveled_m = 0.0;
  double distance_traveled_me = 0.0;
  std::uint64_t view_targets = 0;
  double planning_success_rate = 0.0;
  double avg_update_time_s = 0.0;
  double surface_coverage = 0.0;
  double free_space_completeness = 0.0;
  std::uint64_t frontier_triangles_remaining = 0;
  std::string terminated_because;
  std::string metrics_json;  // the run's whole metrics.json (JSON object text)

  friend bool operator==(const RunSummarySample&, const RunSummarySample&) = default;
};

static_assert(std::is_trivially_copyable_v<CameraPoseSample>);
static_assert(std::is_trivially_copyable_v<MapStatsSample>);
static_assert(std::is_trivially_copyable_v<ViewSelectionStatsSample>);
static_assert(std::is_trivially_copyable_v<ComponentTimingSample>);
static_assert(std::is_trivially_copyable_v<ObjectStatsSample>);

}  // namespace vantage::telemetry
