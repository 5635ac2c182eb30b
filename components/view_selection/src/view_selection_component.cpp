#include "vantage/view_selection/view_selection_component.hpp"

#include "vantage/view_selection/snapshot_queries.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace vantage::view_selection {

ViewSelectionComponent::ViewSelectionComponent(const ViewSelectionComponentConfig& config,
                                               robot::RobotModelPtr robot,
                                               std::unique_ptr<Valuation> valuation,
                                               robot::Configuration start)
    : config_(config),
      robot_(std::move(robot)),
      valuation_(valuation.get()),
      selector_(config.selection, std::move(valuation)),
      t_plan_(config.t_plan_prior_s, config.ewma_alpha),
      plan_end_(std::move(start)),
      changed_(config.geodesic, config.likely_changed_probability),
      view_targets_(config.selection.target_min_spacing_m, config.selection.target_min_area_m2) {}

bool ViewSelectionComponent::step(runtime::Context& context) {
  if (const auto view = map.read(); view.value != nullptr && view.is_new) {
    snapshot_ = *view.value;
  }
  if (const auto view = objects.read(); view.value != nullptr && view.is_new) {
    object_snapshot_ = *view.value;
    objects_changed_ = true;
  }
  // The carved map before the first frame says nothing worth planning on.
  if (snapshot_ == nullptr || snapshot_->integration_count() == 0) return false;
  if (snapshot_->integration_count() != last_integrations_) {
    map_changed_ = true;
    last_integrations_ = snapshot_->integration_count();
  }
  PlanFeedback fb;
  if (const auto view = feedback.read(); view.value != nullptr) fb = *view.value;
  // Execution restarted from where the robot was measured to be: plan from there.
  if (fb.restarts != restarts_seen_) {
    restarts_seen_ = fb.restarts;
    plan_end_ = fb.configuration;
    last_update_planned_ = true;
    auto body = std::make_shared<mapping::FreeRegion>(body_at_restarts_ ? *body_at_restarts_
                                                                        : mapping::FreeRegion{});
    // Grown by half a voxel's diagonal: every voxel whose cell a sphere touches has its centre
    // inside (MapSnapshot::is_ball_free checks cells, the region centres).
    const double grow_m = 0.5 * std::sqrt(3.0) * snapshot_->voxel_size_m();
    std::vector<robot::CollisionSphere> spheres;
    robot_->collision_spheres(fb.configuration, spheres);
    for (std::size_t i = robot_->fixed_sphere_count(); i < spheres.size(); ++i) {
      body->spheres.push_back({spheres[i].center_W, spheres[i].radius_m + grow_m});
    }
    body_at_restarts_ = std::move(body);
  }
  const std::uint64_t pending = plans_pushed_ - fb.plans_finished;
  if (pending >= static_cast<std::uint64_t>(config_.plan_queue_k)) return false;
  // Without new map information, a failed update would fail again: wait for the next snapshot.
  if (!map_changed_ && !last_update_planned_) return false;

  const auto wall_start = std::chrono::steady_clock::now();
  ViewSelectionReport rep;
  // Re-mesh only when the map changed since the last mesh (updates also run on execution
  // feedback alone, to keep the plan queue filled).
  if (meshed_integrations_ != snapshot_->integration_count()) {
    const auto t0 = std::chrono::steady_clock::now();
    mesher_.update(*snapshot_);
    meshed_integrations_ = snapshot_->integration_count();
    const mapping::LabeledMesh& mesh = mesher_.mesh();
    view_targets_.update(mesh, mesher_.last_change());
    surface_triangles_ = mesh.size() - view_targets_.frontier_labels();
    rep.mesh_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    objects_changed_ = true;
  }
  if (object_snapshot_ && objects_changed_) update_objects(rep);
  rep.surface_triangles = surface_triangles_;
  rep.frontier_triangles = view_targets_.frontier_triangles();
  const double d_planmax =
      std::max(runtime::plan_length_limit(t_plan_.estimate_s(), config_.t_map_s, config_.d_map_me),
               config_.d_map_me);
  SnapshotQueries queries(snapshot_, body_at_restarts_);
  // The robot came to rest when it reported idle with every pushed plan finished; a frame
  // stamped at or after that moment shows the map from where it rests.
  if (pending == 0 && fb.idle) {
    if (idle_since_plans_ != fb.plans_finished) {
      idle_since_plans_ = fb.plans_finished;
      idle_since_s_ = fb.stamp_s;
    }
  } else {
    idle_since_plans_ = kNotIdle;
  }
  const bool robot_settled = idle_since_plans_ != kNotIdle && snapshot_->stamp_s() >= idle_since_s_;
  const UpdateResult result = selector_.update({queries,
                                                {},
                                                *robot_,
                                                plan_end_,
                                                d_planmax,
                                                robot_settled,
                                                &mesher_.mesh(),
                                                &config_.camera,
                                                object_snapshot_ ? &changed_.context() : nullptr,
                                                &view_targets_.targets()});
  map_changed_ = false;
  last_update_planned_ = result.plan.has_value();
  // kWaiting: nothing to do until a new snapshot shows the map from where the robot rests.
  // pending < k was checked above, so the plan queue has room: the push cannot be refused.
  if (result.plan && plans.try_push(*result.plan)) {
    plan_end_ = result.plan->end;
    ++plans_pushed_;
  }

  // kNoPlannableFrontier ends the run only once the robot rests and the map shows its view.
  const bool ends_run = result.status == UpdateStatus::kNoFrontier ||
                        result.status == UpdateStatus::kNoValuableTarget ||
                        (result.status == UpdateStatus::kNoPlannableFrontier && robot_settled);
  // Before a run ends for want of frontier, walls on the bounds that no ray hit become
  // frontier too (mapping::MeshOptions::frontier_on_bounds); the next update re-meshes.
  if (ends_run && result.status != UpdateStatus::kNoValuableTarget &&
      config_.selection.frontier_on_bounds_before_ending && !mesher_.options().frontier_on_bounds) {
    mesher_.set_options(mapping::MeshOptions{true});
    meshed_integrations_ = kNotMeshed;
    map_changed_ = true;
    view_targets_before_bounds_frontier_ = selector_.stats().view_targets;
  } else if (ends_run) {
    terminated_because_ = std::string(to_string(result.status));
    context.request_stop();
  } else if (config_.selection.stop_when_objects_complete &&
             changed_.likely_changed_triangles() > 0 && changed_.near_changed_frontier() == 0) {
    terminated_because_ = "objects complete";
    context.request_stop();
  }

  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double duration_s = config_.modeled_timing ? config_.modeled_update_s : wall_s;
  t_plan_.add_measurement(duration_s);
  context.report_duration_s(duration_s);
  update_durations_.add(duration_s);

  rep.stamp_s = context.now_s();
  rep.map_integrations = snapshot_->integration_count();
  rep.status = result.status;
  rep.stats = selector_.stats();
  rep.valuation = valuation_->stats();
  rep.timing = result.timing;
  rep.view_target_candidates = result.view_target_count;
  if (selector_.current_target() && !selector_.current_target()->to_start) {
    rep.target_W = selector_.current_target()->target.position_W;
    rep.T_W_C_view = robot_->camera_pose(selector_.current_target()->goal);
  }
  rep.plan_length_limit_me = d_planmax;
  rep.likely_changed_triangles = changed_.likely_changed_triangles();
  rep.near_changed_frontier = changed_.near_changed_frontier();
  rep.duration_s = duration_s;
  last_report_ = rep;
  (void)report.try_push(std::move(rep));
  return true;
}

mapping::LabeledMesh ViewSelectionComponent::take_mesh() {
  meshed_integrations_ = kNotMeshed;
  map_changed_ = true;
  return mesher_.take_mesh();
}

void ViewSelectionComponent::update_objects(ViewSelectionReport& rep) {
  const auto t0 = std::chrono::steady_clock::now();
  objects_changed_ = false;
  changed_.update(mesher_.mesh(), object_snapshot_->grid,
                  config_.selection.near_changed_distance_m);
  rep.objects_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  objects_update_durations_.add(rep.objects_s);
}

}  // namespace vantage::view_selection
