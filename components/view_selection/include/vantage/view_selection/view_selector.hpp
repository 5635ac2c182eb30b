// One view-selection update (paper alg. 1 with rechecking, §5): keep the current target while it
// is valid and extend the plan toward it; otherwise rank frontier targets by the valuation,
// suggest viewing poses, filter them in the paper's order (static reachability, collision,
// non-visibility, non-measurability) and plan to the first pose that works.
//
// Structure vs state: ViewSelectionConfig and the valuation are fixed at construction; the
// selector keeps the per-run state (current target, measurability bins, counters).
// Thread safety: one thread calls update(); stats() may be copied out by that thread only.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/common/yaml_reader.hpp"
#include "vantage/robot/robot_model.hpp"
#include "vantage/view_selection/map_queries.hpp"
#include "vantage/view_selection/path_planner.hpp"
#include "vantage/view_selection/planner.hpp"
#include "vantage/view_selection/valuation.hpp"
#include "vantage/view_selection/view_target.hpp"

namespace vantage::view_selection {

struct ViewSelectionConfig {
  double target_min_spacing_m = 0.05;              // subsampling cell of frontier targets
  double target_min_area_m2 = 0.0;                 // cells with less frontier area are ignored
  std::vector<double> standoffs_m{0.6, 1.0, 1.4};  // camera distances along the target normal
  std::vector<double> tilts_rad{0.0, 0.6, 1.1};    // angles between the view ray and the normal
  int tilt_azimuths = 4;                           // directions per non-zero tilt
  // Planning attempts per target before moving to the next one (0: every pose that passes the
  // filters, as in alg. 1). Poses of one target share most of their straight paths, so when the
  // nearest fails the others mostly fail too.
  int max_plans_per_target = 0;
  double measurability_bin_m = 0.1;  // position quantum of the measurability bins
  int max_selections_per_bin = 2;    // paper §8: n = 2
  // Also suggest viewing the target from where the robot is (a pure rotation) when it lies at
  // a distance in [look_from_here_min_m, look_from_here_max_m]: the cheapest way to see what
  // surrounds the robot, and the only one while little free space is known.
  bool look_from_here = true;
  // ... but only as a target's last resort, after every other pose of it failed the filters or
  // planning (inside the initial carve at the start, or in a pocket of known free space), and
  // unseen by the valuation. Rotations in place are the nearest poses of most targets at the
  // edge of the view, so offered like the others they are chosen first, and each sees a
  // sliver: more targets and more failed plans over a run.
  bool look_from_here_only_when_stuck = true;
  double look_from_here_min_m = 0.5;
  double look_from_here_max_m = 2.5;
  // ... and only when the target is at least this far off the current optical axis: a target
  // inside the view is on an occlusion boundary that no rotation can see behind. About 80 % of
  // the camera's smaller half field of view (Kinect: atan(239.5 / 525) = 0.43 rad).
  double look_from_here_min_off_axis_rad = 0.35;
  double min_target_value = 0.0;  // targets valued below this end the run
  // When nothing can be planned to from where the robot rests, go back to the configuration the
  // run started from (the initial carve holds it) and select again from there before the run
  // ends: an arm can wedge itself where every view's path crosses unseen space. At most once
  // per stall (a selection made since re-arms it).
  bool return_to_start_when_stuck = false;
  // End the run once no frontier triangle lies within near_changed_distance_m (geodesic) of a
  // likely-changed triangle, after something was found to have changed (paper §7.3: "if the goal
  // of mapping is specifically to complete known objects, mapping can stop"). Needs object
  // modeling.
  bool stop_when_objects_complete = false;
  double near_changed_distance_m = 0.03;
  // Skip a target that the camera will see from where the queued plans end (inside the image
  // less `queued_view_margin` of its size on each side, within range, in front of the frontier,
  // with a known-free line of sight), while that view is not yet in the map: the motion already
  // planned measures it, so choosing it adds a view target that is dropped one mapping iteration
  // later. Needs UpdateInput::camera; never applies once the robot rests and the map holds a
  // frame from there.
  bool skip_targets_in_queued_view = true;
  double queued_view_margin = 0.1;  // fraction of the image width and height, per side
  // When no frontier is left that can be planned to, mesh the frontier on the bounds' faces too
  // (mapping::MeshOptions::frontier_on_bounds: walls on the bounds that no ray hit, whose free
  // side grazing rays carved) and go on; the run ends when that runs out as well. Read by
  // ViewSelectionComponent.
  bool frontier_on_bounds_before_ending = true;
  // When the straight path to a pose is blocked, plan around the obstacle on a lattice.
  PathPlannerConfig path_planner;
  // Reads the `view_selection.*` keys; throws ConfigError for bad ones.
  void read(YamlReader& reader);
  // Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

enum class UpdateStatus {
  kContinued,            // kept the current target and extended the plan toward it
  kWaiting,              // at the target's pose, waiting for the map to see it from there
  kSelected,             // chose a new target and planned toward it
  kNoFrontier,           // the map has no frontier left (termination)
  kNoPlannableFrontier,  // every target failed a filter or planning (termination if idle)
  kNoValuableTarget,     // the best target is below min_target_value (termination)
};
std::string_view to_string(UpdateStatus status);

struct FilterCounts {
  std::uint64_t reachability = 0;
  std::uint64_t collision = 0;
  std::uint64_t visibility = 0;
  std::uint64_t measurability = 0;
};

// Cumulative counters of a run (the paper's table columns come from these).
struct ViewSelectionStats {
  std::uint64_t updates = 0;
  std::uint64_t view_targets = 0;  // targets selected (each successful selection counts)
  std::uint64_t targets_tried = 0;
  std::uint64_t candidates_suggested = 0;
  FilterCounts rejected;
  std::uint64_t plans_tried = 0;
  std::uint64_t plans_succeeded = 0;
  std::uint64_t plans_via_path = 0;            // succeeded through the lattice path planner
  std::uint64_t paths_gave_up = 0;             // failed: the lattice search ran out of budget
  std::uint64_t paths_not_found = 0;           // failed: no path, or an invalid endpoint
  std::uint64_t targets_seen = 0;              // dropped because they became free (rechecking)
  std::uint64_t targets_unmeasurable = 0;      // reached but never measured
  std::uint64_t look_from_here_fallbacks = 0;  // targets selected with a last-resort rotation
  std::uint64_t returns_to_start = 0;          // return_to_start_when_stuck motions begun
  std::uint64_t targets_in_queued_view = 0;    // skipped: the queued plans' last view sees them
  double planning_success_rate() const {
    return plans_tried == 0 ? 1.0 : static_cast<double>(plans_succeeded) / plans_tried;
  }
};

// Wall-clock breakdown of one update, seconds.
struct UpdateTiming {
  double targets_s = 0, suggestion_s = 0, valuation_s = 0, reachability_s = 0, collision_s = 0,
         visibility_s = 0, measurability_s = 0, planning_s = 0, total_s = 0;
};

struct CurrentTarget {
  ViewTarget target;
  robot::Configuration goal;  // configuration of the chosen viewing pose
  std::uint64_t bin = 0;
  // Waypoints of a lattice path still to pass before the goal (empty: straight to the goal).
  std::vector<robot::Configuration> via;
  bool to_start = false;  // return_to_start_when_stuck: `target` is none, `goal` the start
};

struct UpdateInput {
  const MapQueries& map;
  std::span<const FrontierTriangle> frontier;
  const robot::RobotModel& robot;
  const robot::Configuration& plan_start;  // where the robot will be when queued plans end
  double max_plan_length_me;               // D_planmax for this update
  // True when the robot has finished every queued plan and the map holds a frame taken there:
  // only then can a target that the robot reached be judged unmeasurable.
  bool settled_and_observed = false;
  // The labeled mesh that `frontier` was extracted from, for valuations that render it.
  const mapping::LabeledMesh* mesh = nullptr;
  // The depth camera, for skip_targets_in_queued_view (null: no target is skipped).
  const CameraIntrinsics* camera = nullptr;
  // Object modeling's view of `mesh`, for the valuation (null: none).
  const ObjectContext* objects = nullptr;
  // The view targets of `frontier`, kept by a ViewTargetIndex (null: extracted from `frontier`
  // with the config's spacing and minimum area, which the index must share).
  const std::vector<ViewTarget>* view_targets = nullptr;
};

struct UpdateResult {
  UpdateStatus status = UpdateStatus::kNoFrontier;
  std::optional<Plan> plan;
  std::size_t view_target_count = 0;  // candidates after subsampling
  UpdateTiming timing;
};

class ViewSelector {
 public:
  // Throws std::invalid_argument for an invalid config or a null valuation.
  ViewSelector(ViewSelectionConfig config, std::unique_ptr<Valuation> valuation);

  UpdateResult update(const UpdateInput& input);
  // Starts over as a new selector would (no current target, no measurability bins, zero
  // statistics) but keeps the scratch buffers, so that the next update is a new selection at the
  // cost it has in a running loop (benchmarks). The valuation keeps its own state.
  void reset();

  const ViewSelectionStats& stats() const { return stats_; }
  const std::optional<CurrentTarget>& current_target() const { return target_; }
  const ViewSelectionConfig& config() const { return config_; }
  std::string_view valuation_name() const { return valuation_->name(); }
  const Valuation& valuation() const { return *valuation_; }

  // Suggested camera poses for a target (SUGGESTVIEWINGPOSES): along the normal and tilted
  // around it at each standoff, looking at the target. Appends to `out`.
  // With look_from_here and not look_from_here_only_when_stuck, the camera position of
  // T_W_C_here (the pose at the start of planning) is one more candidate position.
  void suggest_viewing_poses(const ViewTarget& target, std::uint32_t target_index,
                             const Isometry3& T_W_C_here, std::vector<CandidatePose>& out) const;
  // The rotation in place toward the target from T_W_C_here, when look_from_here allows it for
  // this target (distance, side, off the current axis).
  std::optional<CandidatePose> look_from_here_pose(const ViewTarget& target,
                                                   std::uint32_t target_index,
                                                   const Isometry3& T_W_C_here) const;
  // Has the target moved off the frontier (TARGETINFREESPACE)? True when the voxel just behind
  // the frontier point is no longer unseen.
  static bool target_seen(const MapQueries& map, const ViewTarget& target);
  // Will the camera at T_W_C (T_C_W its inverse) see the target (skip_targets_in_queued_view's
  // test)?
  bool target_in_view(const MapQueries& map, const CameraIntrinsics& camera, const Isometry3& T_W_C,
                      const Isometry3& T_C_W, const ViewTarget& target) const;
  // Measurability bin of a target: position cell (measurability_bin_m) x 6 normal directions.
  std::uint64_t bin_of(const ViewTarget& target) const;

 private:
  // One planning attempt (counted in plans_tried) from the plan start toward `goal`: straight to
  // `leg_goal` (== goal, or the next waypoint of a lattice path), checked to its end when
  // `check_to_goal`; when that is blocked, the first leg of a lattice path to `goal`, whose
  // remaining waypoints replace `via`.
  std::optional<Plan> try_plan(const UpdateInput& input, const robot::Configuration& leg_goal,
                               const robot::Configuration& goal, bool check_to_goal,
                               UpdateTiming& timing, std::vector<robot::Configuration>& via);
  UpdateResult select(const UpdateInput& input, UpdateResult result);

  ViewSelectionConfig config_;
  std::unique_ptr<Valuation> valuation_;
  InterpolationPlanner planner_;
  std::unique_ptr<PathPlanner> path_planner_;  // the config's method
  std::optional<CurrentTarget> target_;
  std::optional<robot::Configuration> start_;  // the plan start of the first update
  bool returned_to_start_ = false;             // since the last selection
  std::map<std::uint64_t, int> selections_per_bin_;
  ViewSelectionStats stats_;
  // Scratch buffers reused across updates (no allocation once warmed up).
  std::vector<ViewTarget> targets_;
  std::vector<CandidatePose> candidates_;
  std::vector<std::uint32_t> candidate_begin_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> candidate_range_;  // per target
  // Targets valued lazily (Valuation::values_targets_alone): a max-heap of bounds and values,
  // ties to the lower index, as the stable sort of the values would order them.
  struct LazyEntry {
    double value = 0.0;
    std::uint32_t target = 0;
    bool exact = false;  // value is the target's value, not a bound of it
    friend bool operator<(const LazyEntry& a, const LazyEntry& b) {
      return a.value != b.value ? a.value < b.value : a.target > b.target;
    }
  };
  std::vector<LazyEntry> lazy_heap_;
  std::vector<double> values_;
  std::vector<robot::Configuration> via_;
  std::vector<std::uint32_t> order_;
  std::vector<robot::CollisionSphere> spheres_;
  // A target's poses in best-first order: key = a lower bound of the camera's path (the view
  // distance) until IK solved the pose (solution >= 0 indexes solved_), then its path_length.
  struct CandidateOrder {
    double key_me = 0.0;
    std::uint32_t candidate = 0;
    int solution = -1;
    auto operator<=>(const CandidateOrder&) const = default;
  };
  std::vector<CandidateOrder> best_first_;
  std::vector<robot::Configuration> solved_;
  std::vector<std::pair<double, double>> tilt_cos_sin_;     // per configured tilt
  std::vector<std::pair<double, double>> azimuth_cos_sin_;  // per azimuth of a non-zero tilt
  mutable std::vector<Vec3> directions_;                    // scratch of suggest_viewing_poses
  mutable std::vector<Mat3> rotations_;                     // the same, one per direction
};

}  // namespace vantage::view_selection
