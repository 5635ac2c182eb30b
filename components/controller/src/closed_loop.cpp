#include "vantage/controller/closed_loop.hpp"

#include "vantage/controller/component_configs.hpp"
#include "vantage/controller/coverage_tracker.hpp"
#include "vantage/controller/object_evaluation.hpp"
#include "vantage/controller/results.hpp"

#include "robot_setup.hpp"

#include <chrono>
#include <iomanip>
#include <stdexcept>

#include "vantage/execution/execution.hpp"
#include "vantage/mapping/completeness.hpp"
#include "vantage/mapping/map_file.hpp"
#include "vantage/mapping/mapping_component.hpp"
#include "vantage/robot/free_flyer.hpp"
#include "vantage/runtime/graph.hpp"
#include "vantage/runtime/stepped_executor.hpp"
#include "vantage/runtime/threaded_executor.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/ground_truth.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/view_selection/view_selection_component.hpp"
#ifdef VANTAGE_WITH_DDS
#include "vantage/telemetry/telemetry_hub.hpp"
#endif

namespace vantage::controller {

namespace {

using Clock = std::chrono::steady_clock;
using view_selection::SnapshotPtr;

// What the monitor publishes over DDS: a ring push per sample on the monitor's thread (the hub's
// own thread does the DDS writes). Empty (a no-op) when telemetry is off or not built.
class TelemetrySink {
 public:
  TelemetrySink() = default;
#ifdef VANTAGE_WITH_DDS
  explicit TelemetrySink(telemetry::Reporter reporter) : reporter_(std::move(reporter)) {}
  explicit operator bool() const {
    return reporter_.connected();
  }
  void update(const SeriesRow& row, const view_selection::ViewSelectionReport& rep) {
    telemetry::CameraPoseSample pose;
    pose.stamp_s = row.virtual_time_s;
    pose.iteration = row.iteration;
    pose.x = row.camera_position_m.x();
    pose.y = row.camera_position_m.y();
    pose.z = row.camera_position_m.z();
    pose.qw = row.camera_orientation.w();
    pose.qx = row.camera_orientation.x();
    pose.qy = row.camera_orientation.y();
    pose.qz = row.camera_orientation.z();
    (void)reporter_.report(pose);
    telemetry::ViewSelectionStatsSample vs;
    vs.stamp_s = row.virtual_time_s;
    vs.updates = rep.stats.updates;
    vs.targets_tried = rep.stats.targets_tried;
    vs.rejected_reachability = rep.stats.rejected.reachability;
    vs.rejected_collision = rep.stats.rejected.collision;
    vs.rejected_visibility = rep.stats.rejected.visibility;
    vs.rejected_measurability = rep.stats.rejected.measurability;
    vs.plans_tried = rep.stats.plans_tried;
    vs.plans_succeeded = rep.stats.plans_succeeded;
    vs.last_update_duration_s = rep.timing.total_s + rep.mesh_s;
    vs.has_target = rep.target_W.has_value();
    if (rep.target_W) {
      vs.target_x = rep.target_W->x();
      vs.target_y = rep.target_W->y();
      vs.target_z = rep.target_W->z();
    }
    (void)reporter_.report(vs);
  }
  void map_stats(double now_s, const mapping::MapSnapshot& s,
                 const view_selection::ViewSelectionReport& rep, double coverage,
                 double completeness) {
    telemetry::MapStatsSample m;
    m.stamp_s = now_s;
    m.iteration = s.integration_count();
    const auto counts = s.state_counts();
    m.observed_voxels = counts[1] + counts[2];
    m.allocated_blocks = s.block_count();
    m.surface_triangles = rep.surface_triangles;
    m.frontier_triangles = rep.frontier_triangles;
    m.surface_coverage = coverage;
    m.free_space_completeness = completeness;
    (void)reporter_.report(m);
  }
  void object_stats(double now_s, const object_modeling::ObjectSnapshot& o,
                    const view_selection::ViewSelectionReport& rep) {
    telemetry::ObjectStatsSample s;
    s.stamp_s = now_s;
    s.frames = o.frames;
    s.map_iteration = o.map_integrations;
    s.objects = o.objects.size();
    for (const object_modeling::ObjectModel& object : o.objects) {
      s.objects_complete += object.complete() ? 1 : 0;
      s.object_frontier_triangles += object.frontier_triangles;
      s.object_area_m2 += object.region.area_m2;
    }
    s.likely_changed_triangles = o.likely_changed_triangles;
    s.near_changed_frontier = rep.near_changed_frontier;
    s.added_pixels = o.added_pixels;
    s.removed_pixels = o.removed_pixels;
    s.evidence_pixels = o.evidence_pixels;
    s.detect_s = o.detect_s;
    s.fuse_s = o.fuse_s;
    s.segment_s = o.segment_s;
    (void)reporter_.report(s);
  }

 private:
  telemetry::Reporter reporter_;
#else
  explicit operator bool() const {
    return false;
  }
  void update(const SeriesRow&, const view_selection::ViewSelectionReport&) {}
  void map_stats(double, const mapping::MapSnapshot&, const view_selection::ViewSelectionReport&,
                 double, double) {}
  void object_stats(double, const object_modeling::ObjectSnapshot&,
                    const view_selection::ViewSelectionReport&) {}
#endif
};

// Evaluates the ground-truth figures on new snapshots, records the series, reports progress,
// and stops the run at the configured limits.
class MonitorComponent final : public runtime::Component {
 public:
  MonitorComponent(const RunConfig& config, std::shared_ptr<const sim::GroundTruth> truth,
                   robot::RobotModelPtr robot, ProgressCallback progress, Clock::time_point start,
                   TelemetrySink telemetry)
      : config_(config),
        truth_(std::move(truth)),
        tracker_(truth_),
        robot_(std::move(robot)),
        progress_(std::move(progress)),
        start_(start),
        telemetry_(std::move(telemetry)) {}

  bool step(runtime::Context& context) override {
    bool work = false;
    if (auto v = map.read(); v.value != nullptr && v.is_new) {
      snapshot_ = *v.value;
      work = true;
    }
    if (auto v = robot_state.read(); v.value != nullptr && v.is_new) {
      state_ = *v.value;
      work = true;
    }
    if (auto v = report.read(); v.value != nullptr && v.is_new) {
      report_ = *v.value;
      have_report_ = true;
      work = true;
    }
    // Object modeling's snapshots go to telemetry only (the run's results read the component).
    if (auto v = objects.read(); v.value != nullptr && v.is_new && *v.value && telemetry_)
      telemetry_.object_stats(context.now_s(), **v.value, report_);
    if (!work || snapshot_ == nullptr) return work;
    const std::uint64_t iteration = snapshot_->integration_count();
    const bool evaluate =
        iteration != evaluated_iteration_ &&
        (iteration % static_cast<std::uint64_t>(config_.output.metrics_every_iterations) == 0 ||
         evaluated_iteration_ == 0);
    if (evaluate) {
      evaluate_figures(*snapshot_);
      evaluated_iteration_ = iteration;
      if (telemetry_)
        telemetry_.map_stats(context.now_s(), *snapshot_, report_, coverage_, completeness_);
    }
    if (have_report_ && report_.stamp_s != last_report_stamp_) {
      last_report_stamp_ = report_.stamp_s;
      SeriesRow row = make_row(context.now_s());
      series_.push_back(row);
      if (report_.stats.view_targets > recorded_view_targets_ && report_.target_W &&
          report_.T_W_C_view) {
        recorded_view_targets_ = report_.stats.view_targets;
        view_target_rows_.push_back({row.iteration, row.virtual_time_s, report_.stats.view_targets,
                                     *report_.target_W, *report_.T_W_C_view});
      }
      if (progress_) progress_(row);
      if (telemetry_) telemetry_.update(row, report_);
    }
    if (config_.limits.max_iterations > 0 && iteration >= config_.limits.max_iterations) {
      limit_reason_ = "iteration limit";
      context.request_stop();
    }
    if (config_.limits.max_wall_time_s > 0 &&
        std::chrono::duration<double>(Clock::now() - start_).count() >=
            config_.limits.max_wall_time_s) {
      limit_reason_ = "wall-time limit";
      context.request_stop();
    }
    context.report_duration_s(0.0);
    return true;
  }

  void evaluate_figures(const mapping::MapSnapshot& s) {
    const Clock::time_point begin = Clock::now();
    tracker_.update(s);  // the samples around what changed since the last evaluation
    coverage_ = tracker_.coverage();
    completeness_ = tracker_.completeness();
    evaluation_wall_s_ += std::chrono::duration<double>(Clock::now() - begin).count();
  }

  SeriesRow make_row(double now_s) const {
    SeriesRow row;
    row.iteration = snapshot_ ? snapshot_->integration_count() : 0;
    row.virtual_time_s = now_s;
    row.wall_time_s = std::chrono::duration<double>(Clock::now() - start_).count();
    row.surface_coverage = coverage_;
    row.free_space_completeness = completeness_;
    row.frontier_triangles = report_.frontier_triangles;
    row.distance_traveled_m = state_.distance_traveled_m;
    row.distance_traveled_me = state_.distance_traveled_me;
    row.view_targets = report_.stats.view_targets;
    row.planning_success_rate = report_.stats.planning_success_rate();
    row.update_time_s = report_.duration_s;
    row.likely_changed_triangles = report_.likely_changed_triangles;
    row.near_changed_frontier = report_.near_changed_frontier;
    row.updates = report_.stats.updates;
    if (state_.configuration.size() > 0) {
      const Isometry3 T_W_B = robot_->camera_body_pose(state_.configuration);
      row.camera_position_m = T_W_B.translation();
      row.camera_orientation = Quat(T_W_B.linear());
    }
    return row;
  }

  runtime::InputPort<SnapshotPtr>& map = add_latest_input<SnapshotPtr>("map");
  runtime::InputPort<execution::RobotState>& robot_state =
      add_latest_input<execution::RobotState>("robot");
  runtime::InputPort<view_selection::ViewSelectionReport>& report =
      add_latest_input<view_selection::ViewSelectionReport>("report");
  runtime::InputPort<object_modeling::ObjectSnapshotPtr>& objects =
      add_latest_input<object_modeling::ObjectSnapshotPtr>("objects", runtime::kOptional);

  const std::vector<SeriesRow>& series() const { return series_; }
  const std::vector<ViewTargetRow>& view_target_rows() const { return view_target_rows_; }
  const std::string& limit_reason() const { return limit_reason_; }
  const SnapshotPtr& snapshot() const { return snapshot_; }
  const execution::RobotState& state() const { return state_; }
  double coverage() const { return coverage_; }
  double completeness() const { return completeness_; }
  double evaluation_wall_s() const { return evaluation_wall_s_; }

 private:
  const RunConfig& config_;
  std::shared_ptr<const sim::GroundTruth> truth_;
  CoverageTracker tracker_;
  robot::RobotModelPtr robot_;
  ProgressCallback progress_;
  Clock::time_point start_;
  SnapshotPtr snapshot_;
  execution::RobotState state_;
  view_selection::ViewSelectionReport report_;
  bool have_report_ = false;
  double last_report_stamp_ = -1.0;
  std::uint64_t evaluated_iteration_ = 0;
  double coverage_ = 0.0;
  double completeness_ = 0.0;
  double evaluation_wall_s_ = 0.0;  // evaluate_figures(), summed
  std::vector<SeriesRow> series_;
  std::uint64_t recorded_view_targets_ = 0;
  std::vector<ViewTargetRow> view_target_rows_;
  std::string limit_reason_;
  TelemetrySink telemetry_;
};

// The map config of a run: the config's, inside the scene's bounds; validated, like the camera.
mapping::MapConfig checked_map_config(const RunConfig& config, const sim::Scene& scene) {
  mapping::MapConfig map_config = config.map;
  map_config.bounds_m = scene.bounds;
  map_config.validate();
  config.camera.validate();
  return map_config;
}

// The ground truth of a run: the scene's observable surface and free space (an arm's: what its
// camera can see).
std::shared_ptr<const sim::GroundTruth> make_ground_truth(const RunConfig& config,
                                                          const sim::Scene& scene,
                                                          const mapping::MapConfig& map_config,
                                                          const sim::DepthCamera& camera,
                                                          const detail::RobotSetup& setup,
                                                          double& robot_observable_fraction) {
  sim::GroundTruthParams gt;
  gt.voxel_size_m = config.output.ground_truth_free_voxel_m > 0
                        ? config.output.ground_truth_free_voxel_m
                        : map_config.voxel_size_m;
  gt.robot_radius_m = config.robot_radius_m;
  gt.min_range_m = config.camera.min_range_m;
  gt.max_range_m = config.camera.max_range_m;
  auto truth = std::make_shared<sim::GroundTruth>(scene, gt);
  robot_observable_fraction = 1.0;
  if (setup.arm) {
    robot_observable_fraction =
        detail::restrict_to_arm_observable(*truth, camera, *setup.arm, config, scene);
  }
  return truth;
}

}  // namespace

MapEvaluation evaluate_map(const RunConfig& config, const mapping::MapSnapshot& map,
                           const std::filesystem::path& map_file) {
  const sim::Scene scene = sim::load_scene(config.require_scene());
  const mapping::MapConfig map_config = checked_map_config(config, scene);
  mapping::check_map_matches(map_file, map, map_config);
  const detail::RobotSetup setup = detail::make_robot(config, scene);
  const sim::DepthCamera camera(scene, config.camera, config.noise);
  double fraction = 1.0;
  const auto truth = make_ground_truth(config, scene, map_config, camera, setup, fraction);
  MapEvaluation e;
  e.iterations = map.integration_count();
  e.surface_coverage = truth->surface_coverage(mapping::make_observed_predicate(map));
  e.free_space_completeness =
      truth->free_space_completeness(mapping::make_known_free_predicate(map));
  return e;
}

int evaluate_command(const std::string& config_file, const std::vector<std::string>& overrides,
                     const std::string& map_file, std::ostream& out, std::ostream& err) {
  try {
    const RunConfig config = load_run_config(config_file, overrides);
    const mapping::MapSnapshot map = mapping::read_map_file(map_file);
    const MapEvaluation e = evaluate_map(config, map, map_file);
    out << std::setprecision(10) << "{\"map\": \"" << map_file
        << "\", \"iterations\": " << e.iterations
        << ", \"surface_coverage\": " << e.surface_coverage
        << ", \"free_space_completeness\": " << e.free_space_completeness << "}\n";
    return 0;
  } catch (const std::exception& e) {
    err << "vantage evaluate: " << e.what() << "\n";
    return 2;
  }
}

robot::RobotModelPtr make_robot_model(const RunConfig& config, const sim::Scene& scene) {
  return detail::make_robot(config, scene).model;
}

void check_run_config(const RunConfig& config, const sim::Scene& scene) {
  (void)checked_map_config(config, scene);
  (void)detail::make_robot(config, scene);
}

RunOutcome run_closed_loop(const RunConfig& config, const ProgressCallback& progress,
                           const GraphExtension& extend) {
  const auto wall_start = Clock::now();
  const sim::Scene scene = sim::load_scene(config.require_scene());

  const mapping::MapConfig map_config = checked_map_config(config, scene);

  detail::RobotSetup setup = detail::make_robot(config, scene);
  const robot::RobotModelPtr robot = setup.model;
  const robot::Configuration start = setup.start;

  auto camera = std::make_shared<const sim::DepthCamera>(scene, config.camera, config.noise);
  double robot_observable_fraction = 1.0;
  std::shared_ptr<const sim::GroundTruth> truth =
      make_ground_truth(config, scene, map_config, *camera, setup, robot_observable_fraction);

  const view_selection::ViewSelectionComponentConfig vs = make_view_selection_config(config);
  auto valuation = make_valuation(config);

  mapping::MappingComponentConfig mc;
  mc.map = map_config;
  mc.initial_free = setup.initial_free;

  // Object modeling: the background map, checked against this run's map, made renderable.
  const ObjectModelingSetup om = make_object_modeling(config, map_config);
  const std::shared_ptr<const object_modeling::BackgroundModel>& background = om.background;
  const object_modeling::ObjectModelingComponentConfig& omc = om.config;

#ifdef VANTAGE_WITH_DDS
  // DDS starts before anything runs, so a profile that cannot start is an error up front.
  std::unique_ptr<telemetry::TelemetryHub> hub;
  TelemetrySink sink;
  if (config.telemetry.enabled) {
    hub = std::make_unique<telemetry::TelemetryHub>(config.telemetry);
    sink = TelemetrySink(hub->make_reporter("monitor", 1024));
  }
#else
  TelemetrySink sink;
#endif
  const double t_map = config.timing.t_map_s;
  // realtime.threads: the threaded executor's thread settings (the stepped one ignores them).
  auto schedule = [&](const std::string& name, runtime::ScheduleConfig base = {}) {
    return config.realtime.schedule(name, base);
  };
  runtime::GraphBuilder b;
  auto& exec = b.add<execution::ExecutionComponent>(
      "execution", schedule("execution", {.period_s = t_map, .modeled_duration_s = 0.0}),
      execution::ExecutionConfig{config.timing.d_map_me}, robot, start);
  auto& cam = b.add<detail::SimCameraComponent>(
      "camera", schedule("camera", {.modeled_duration_s = 0.0}), camera, setup, config, scene);
  b.add<mapping::MappingComponent>("mapping", schedule("mapping", {.modeled_duration_s = t_map}),
                                   mc);
  auto& vsel = b.add<view_selection::ViewSelectionComponent>(
      "view_selection", schedule("view_selection"), vs, robot, std::move(valuation), start);
  auto& monitor =
      b.add<MonitorComponent>("monitor", schedule("monitor", {.modeled_duration_s = 0.0}), config,
                              truth, robot, progress, wall_start, std::move(sink));
  object_modeling::ObjectModelingComponent* objects = nullptr;
  if (background) {
    objects = &b.add<object_modeling::ObjectModelingComponent>(
        "object_modeling", schedule("object_modeling", {.modeled_duration_s = 0.0}), background,
        omc);
    b.connect("object_modeling.objects", "monitor.objects");
  }
  connect_closed_loop(b, "camera.frames", config.timing.plan_queue_k, background != nullptr);
  b.connect("execution.state", "camera.robot");
  b.connect("mapping.snapshot", "monitor.map");
  b.connect("execution.state", "monitor.robot");
  b.connect("view_selection.report", "monitor.report");
  if (extend) extend(b);
  runtime::Graph graph = b.build();

  RunOutcome out;
  out.bounds = scene.bounds;
  // The components live in the executor's graph: collect the results before it goes away.
  auto collect = [&](const runtime::RunResult& result, double virtual_s) {
    out.run = result;
    Metrics& m = out.metrics;
    m.config = config.name;
    m.scene = scene.name;
    m.valuation = config.valuation;
    m.executor = config.executor == ExecutorKind::kStepped ? "stepped" : "threaded";
    m.seed = config.seed;
    const SnapshotPtr& final_map = monitor.snapshot();
    m.iterations = final_map ? final_map->integration_count() : 0;
    m.runtime_virtual_s = virtual_s;
    m.runtime_wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    m.ground_truth_eval_wall_s = monitor.evaluation_wall_s();
    m.ground_truth_eval_fraction =
        m.runtime_wall_s > 0.0 ? m.ground_truth_eval_wall_s / m.runtime_wall_s : 0.0;
    const execution::PlanFollower& follower = exec.follower();
    m.distance_traveled_m = follower.distance_traveled_m();
    m.distance_traveled_me = follower.distance_traveled_me();
    const view_selection::ViewSelectionStats& st = vsel.selector().stats();
    m.view_targets = st.view_targets;
    m.updates = st.updates;
    m.plans_tried = st.plans_tried;
    m.plans_succeeded = st.plans_succeeded;
    m.plans_via_path = st.plans_via_path;
    m.paths_gave_up = st.paths_gave_up;
    m.paths_not_found = st.paths_not_found;
    m.planning_success_rate = st.planning_success_rate();
    m.avg_update_time_s = vsel.update_durations().mean_s();
    m.p99_update_time_s = vsel.update_durations().percentile_s(0.99);
    m.rejected_reachability = st.rejected.reachability;
    m.rejected_collision = st.rejected.collision;
    m.rejected_visibility = st.rejected.visibility;
    m.rejected_measurability = st.rejected.measurability;
    m.targets_seen = st.targets_seen;
    m.targets_unmeasurable = st.targets_unmeasurable;
    m.look_from_here_fallbacks = st.look_from_here_fallbacks;
    m.returns_to_start = st.returns_to_start;
    m.targets_in_queued_view = st.targets_in_queued_view;
    if (const auto before = vsel.view_targets_before_bounds_frontier()) {
      m.view_targets_after_bounds_frontier = st.view_targets - *before;
    }
    const view_selection::ValuationStats& vst = vsel.valuation_stats();
    m.valuation_evaluations = vst.evaluations;
    m.valuation_candidates = vst.candidates;
    m.valuation_candidates_scored = vst.candidates_scored;
    m.robot = robot->name();
    m.robot_observable_fraction = robot_observable_fraction;
    m.max_camera_tracking_error_m = cam.max_camera_tracking_error_m();
    m.collisions = cam.collisions();
    m.self_filtered_pixels = cam.self_filtered_pixels();
    if (final_map) {
      // Over every sample, not incrementally: metrics.json's figures do not rest on the
      // tracker's bookkeeping (coverage_tracker_test checks that the two agree). One pass gives
      // the coverage (GroundTruth::surface_coverage's), each object's and the unobserved samples.
      m.free_space_completeness =
          truth->free_space_completeness(mapping::make_known_free_predicate(*final_map));
      const auto observed = mapping::make_observed_predicate(*final_map);
      const std::vector<sim::SurfaceSample>& samples = truth->observable_samples();
      std::vector<std::size_t> seen(scene.objects.size(), 0), total(scene.objects.size(), 0);
      std::size_t seen_all = 0;
      for (const sim::SurfaceSample& sample : samples) {
        const bool is_seen = observed(sample.point_W, sample.normal_W);
        seen_all += is_seen;
        if (sample.object < 0) continue;
        ++total[sample.object];
        if (is_seen) {
          ++seen[sample.object];
        } else {
          out.unobserved_samples.push_back(sample);
        }
      }
      m.surface_coverage =
          samples.empty() ? 1.0
                          : static_cast<double>(seen_all) / static_cast<double>(samples.size());
      for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (total[i] == 0) continue;
        m.coverage_by_object.emplace_back(scene.objects[i].name,
                                          static_cast<double>(seen[i]) / total[i]);
      }
    }
    m.peak_rss_mib = peak_resident_memory_mib();
    out.final_mesh = vsel.take_mesh();
    out.final_map = final_map;
    out.final_configuration = monitor.state().configuration;
    const std::size_t frontier = out.final_mesh.count(mapping::TriangleLabel::kFrontier);
    m.frontier_triangles_remaining = frontier;
    m.surface_triangles = out.final_mesh.size() - frontier;
    if (result.status == runtime::RunStatus::kFailed) {
      m.terminated_because = "failed: " + result.error;  // before what the others saw meanwhile
    } else if (!vsel.terminated_because().empty()) {
      m.terminated_because = vsel.terminated_because();
    } else if (!monitor.limit_reason().empty()) {
      m.terminated_because = monitor.limit_reason();
    } else if (result.status == runtime::RunStatus::kDeadline) {
      m.terminated_because = "virtual-time limit";
    } else if (result.status == runtime::RunStatus::kInterrupted) {
      m.terminated_because = "interrupted";
    } else {
      m.terminated_because = runtime::to_string(result.status);
    }
    out.series = monitor.series();
    out.view_target_rows = monitor.view_target_rows();
    out.config_yaml = config.effective_yaml;
    if (objects) {
      m.object_modeling = true;
      out.objects = objects->latest();
      out.objects_map_mesh = objects->mesh();
      out.triangle_object = objects->triangle_object();
      out.removed_regions = objects->removed_regions();
      std::vector<std::uint32_t> removed_triangles;
      for (const object_modeling::MeshRegion& r : out.removed_regions)
        removed_triangles.insert(removed_triangles.end(), r.triangles.begin(), r.triangles.end());
      out.removed_mesh = object_modeling::submesh(objects->background().mesh(), removed_triangles);
      m.objects_found = out.objects ? out.objects->objects.size() : 0;
      m.removed_regions = out.removed_regions.size();
      m.likely_changed_triangles = out.objects ? out.objects->likely_changed_triangles : 0;
      const object_modeling::ObjectModelingStats& st = objects->stats();
      const double frames = std::max<double>(1.0, static_cast<double>(st.frames));
      m.change_detection_ms = 1e3 * st.total_detect_s / frames;
      m.change_fusion_ms = 1e3 * st.total_fuse_s / frames;
      m.segmentation_ms = 1e3 * st.total_segment_s / frames;
      // The §7.3 score from the series. Frontier next to what changed that no view can finish
      // (where an object rests on a table) stays to the end: the last iteration is the last one
      // at which the score was above its final value, when the last finishable such triangle
      // went (the paper's measure where the final value is 0).
      m.near_changed_frontier_end =
          out.series.empty() ? -1 : out.series.back().near_changed_frontier;
      for (const SeriesRow& row : out.series) {
        if (row.likely_changed_triangles <= 0) continue;
        if (m.near_changed_frontier_start < 0)
          m.near_changed_frontier_start = row.near_changed_frontier;
        m.near_changed_frontier_peak =
            std::max(m.near_changed_frontier_peak, row.near_changed_frontier);
        if (row.near_changed_frontier > m.near_changed_frontier_end) {
          m.near_changed_frontier_last_iteration = static_cast<std::int64_t>(row.iteration);
          m.near_changed_frontier_last_time_s = row.virtual_time_s;
        }
      }
      m.objects_update_ms = 1e3 * vsel.objects_update_s().mean_s();
      if (out.objects && final_map) {
        const ObjectEvaluation ev = evaluate_objects(
            scene, truth->observable_samples(), out.objects->objects,
            mapping::make_observed_predicate(*final_map), 1.5 * map_config.voxel_size_m);
        m.object_groups_expected = ev.groups_expected;
        m.object_groups_found_once = ev.groups_found_once;
        m.objects_spurious = ev.objects_spurious;
        m.object_precision = ev.worst_precision;
        m.object_recall = ev.worst_recall;
        m.object_model_coverage = ev.worst_model_coverage;
      }
    }
  };
  if (config.executor == ExecutorKind::kStepped) {
    runtime::SteppedExecutor executor(
        std::move(graph),
        runtime::SteppedExecutorConfig{.max_virtual_time_s = config.limits.max_virtual_time_s});
    const runtime::RunResult result = executor.run();
    collect(result, executor.now_s());
  } else {
    runtime::ThreadedExecutorConfig tc;
    tc.max_duration_s = config.limits.max_virtual_time_s;
    runtime::ThreadedExecutor executor(std::move(graph), tc);
    const runtime::RunResult result = executor.run();
    collect(result, result.elapsed_s);
  }
#ifdef VANTAGE_WITH_DDS
  if (hub) {
    telemetry::Reporter timing = hub->make_reporter("controller");
    (void)telemetry::report_component_timing(timing, out.run.stats, out.metrics.runtime_virtual_s);
    hub->flush();
    const Metrics& m = out.metrics;
    telemetry::RunSummarySample summary{m.config,
                                        m.iterations,
                                        m.runtime_virtual_s,
                                        m.runtime_wall_s,
                                        m.distance_traveled_m,
                                        m.distance_traveled_me,
                                        m.view_targets,
                                        m.planning_success_rate,
                                        m.avg_update_time_s,
                                        m.surface_coverage,
                                        m.free_space_completeness,
                                        m.frontier_triangles_remaining,
                                        m.terminated_because,
                                        metrics_json(m)};
    hub->publish_run_summary(summary);
  }
#endif
  return out;
}

}  // namespace vantage::controller
