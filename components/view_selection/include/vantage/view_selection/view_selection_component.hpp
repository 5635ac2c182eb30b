// The view-selection component of the closed loop (paper §4: its own thread). Each update takes
// the newest map snapshot, re-meshes what changed (incremental marching cubes: surface +
// frontier), runs one ViewSelector update and pushes the plan into the plan queue, keeping at
// most k plans pending (the one being executed included). Plan length is limited by eq. 6,
// D_planmax = T_plan * D_map / T_map, with T_plan estimated from measured update durations, and is
// never below D_map (a plan covers at least one mapping iteration's motion).
//
// Ports: "map" (latest MapSnapshot), "feedback" (latest PlanFeedback from execution),
// "objects" (latest ObjectSnapshot from object modeling; optional: with it, each re-meshed
// update labels its mesh's likely-changed triangles from the change grid, computes the geodesic
// distance D_m of every triangle to them (heat method, within geodesic.max_distance_m) for the
// valuation, and reports the paper's §7.3 score: frontier triangles within
// near_changed_distance_m of a likely-changed triangle),
// "plans" (output into the plan queue: connect with capacity k, reject policy),
// "report" (latest ViewSelectionReport, for monitoring and telemetry).
// Virtual time (SteppedExecutor): an update lasts its measured wall time (timing mode measured) or
// modeled_update_s (modeled, deterministic); reported through Context::report_duration_s().
// Termination (reported by name): no frontier left, no frontier that can be planned to (while the
// robot is idle and the map has seen where it stands), no target above the minimum value, and
// (stop_when_objects_complete) no frontier near what changed.
// Thread safety: stepped by one executor thread; the accessors are for after the run.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/object_modeling/geodesic.hpp"
#include "vantage/object_modeling/object_modeling_component.hpp"
#include "vantage/runtime/component.hpp"
#include "vantage/runtime/run_result.hpp"
#include "vantage/runtime/timing.hpp"
#include "vantage/view_selection/changed_distance.hpp"
#include "vantage/view_selection/view_selector.hpp"

namespace vantage::view_selection {

using SnapshotPtr = std::shared_ptr<const mapping::MapSnapshot>;

struct ViewSelectionComponentConfig {
  ViewSelectionConfig selection;
  double t_map_s = 0.2;          // T_map, seconds
  double t_plan_prior_s = 0.05;  // T_plan prior, seconds
  double ewma_alpha = 0.2;
  double d_map_me = 0.02;       // D_map, meter-equivalents per mapping iteration
  int plan_queue_k = 2;         // plans pending at most
  bool modeled_timing = false;  // report modeled_update_s instead of the measured time
  double modeled_update_s = 0.02;
  CameraIntrinsics camera;  // the robot's depth camera (skip_targets_in_queued_view)
  // D_m on the mesh (with an objects input). The geodesic's range bounds its cost: beyond it the
  // valuation uses a straight-line lower bound (ObjectContext).
  object_modeling::HeatGeodesicsConfig geodesic{.max_distance_m = 0.25};
  double likely_changed_probability = 0.6;  // object modeling's threshold (paper: p(m) > 0.6)
};

// What the component publishes after each update.
struct ViewSelectionReport {
  double stamp_s = 0.0;
  std::uint64_t map_integrations = 0;  // frames in the snapshot the update used
  UpdateStatus status = UpdateStatus::kNoFrontier;
  ViewSelectionStats stats;
  ValuationStats valuation;  // the valuation's counters (candidates scored, ...)
  UpdateTiming timing;
  double mesh_s = 0.0;      // wall time of the incremental re-mesh
  double duration_s = 0.0;  // the update's duration: measured, or modeled in modeled timing
  std::size_t surface_triangles = 0;
  std::size_t frontier_triangles = 0;
  std::size_t view_target_candidates = 0;
  std::optional<Vec3> target_W;
  // The camera's optical pose T_W_C at the chosen view of target_W (its goal configuration).
  std::optional<Isometry3> T_W_C_view;
  double plan_length_limit_me = 0.0;
  // With an objects input: likely-changed triangles of the mesh, the frontier triangles within
  // near_changed_distance_m (geodesic) of them (the paper's §7.3 score; -1 without objects), and
  // the wall time of labeling and geodesics.
  std::int64_t likely_changed_triangles = -1;
  std::int64_t near_changed_frontier = -1;
  double objects_s = 0.0;
};

class ViewSelectionComponent final : public runtime::Component {
 public:
  ViewSelectionComponent(const ViewSelectionComponentConfig& config, robot::RobotModelPtr robot,
                         std::unique_ptr<Valuation> valuation, robot::Configuration start);

  bool step(runtime::Context& context) override;

  runtime::InputPort<SnapshotPtr>& map = add_latest_input<SnapshotPtr>("map");
  runtime::InputPort<PlanFeedback>& feedback = add_latest_input<PlanFeedback>("feedback");
  runtime::OutputPort<Plan>& plans = add_output<Plan>("plans");
  runtime::OutputPort<ViewSelectionReport>& report = add_output<ViewSelectionReport>("report");
  runtime::InputPort<object_modeling::ObjectSnapshotPtr>& objects =
      add_latest_input<object_modeling::ObjectSnapshotPtr>("objects", runtime::kOptional);

  // After (or between) runs, on the stepping thread.
  const ViewSelector& selector() const { return selector_; }
  const ValuationStats& valuation_stats() const { return valuation_->stats(); }
  const std::string& terminated_because() const { return terminated_because_; }
  const runtime::DurationStats& update_durations() const { return update_durations_; }
  // Wall time of labeling the mesh from the objects input and computing D_m, per time it ran.
  const runtime::DurationStats& objects_update_s() const { return objects_update_durations_; }
  const mapping::LabeledMesh& mesh() const { return mesher_.mesh(); }
  // Moves the mesh out after a run (no copy of a large mesh); a later step re-meshes everything.
  mapping::LabeledMesh take_mesh();
  const ViewSelectionReport& last_report() const { return last_report_; }
  // View targets selected before the mesher added the frontier on the bounds' faces
  // (ViewSelectionConfig::frontier_on_bounds_before_ending); empty while it has not.
  std::optional<std::uint64_t> view_targets_before_bounds_frontier() const {
    return view_targets_before_bounds_frontier_;
  }

 private:
  // Labels the mesh from the object snapshot and computes D_m (see the file comment).
  void update_objects(ViewSelectionReport& rep);

  ViewSelectionComponentConfig config_;
  robot::RobotModelPtr robot_;
  const Valuation* valuation_;  // owned by selector_
  ViewSelector selector_;
  mapping::IncrementalMesher mesher_;
  runtime::DurationEstimator t_plan_;
  robot::Configuration plan_end_;    // where the robot will be when every pushed plan is done
  std::uint64_t restarts_seen_ = 0;  // PlanFeedback::restarts
  // The robot's collision spheres at each restart's measured configuration: empty space, seen or
  // not (the collision queries' SnapshotQueries region), so that a robot measured where the map
  // has not looked can still turn and move off. Null before the first restart.
  std::shared_ptr<const mapping::FreeRegion> body_at_restarts_;
  std::uint64_t plans_pushed_ = 0;
  static constexpr std::uint64_t kNotIdle = ~std::uint64_t{0};
  std::uint64_t idle_since_plans_ = kNotIdle;  // plans_finished when the robot came to rest
  double idle_since_s_ = 0.0;
  SnapshotPtr snapshot_;
  std::uint64_t last_integrations_ = 0;
  bool map_changed_ = true;
  bool last_update_planned_ = false;
  static constexpr std::uint64_t kNotMeshed = ~std::uint64_t{0};
  std::uint64_t meshed_integrations_ = kNotMeshed;
  std::size_t surface_triangles_ = 0;
  std::string terminated_because_;
  std::optional<std::uint64_t> view_targets_before_bounds_frontier_;
  runtime::DurationStats update_durations_;
  ViewSelectionReport last_report_;
  // Object modeling (with an objects input).
  object_modeling::ObjectSnapshotPtr object_snapshot_;
  bool objects_changed_ = false;
  ChangedDistanceField changed_;
  runtime::DurationStats objects_update_durations_;
  ViewTargetIndex view_targets_;  // of the mesh of meshed_integrations_ frames
};

}  // namespace vantage::view_selection
