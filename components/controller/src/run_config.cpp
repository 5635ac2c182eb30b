#include "vantage/controller/run_config.hpp"

namespace vantage::controller {

namespace {

void read_camera(YamlReader& r, CameraIntrinsics& c, sim::NoiseConfig& noise) {
  r.read("width_px", c.width_px, Range{1, 16384});
  r.read("height_px", c.height_px, Range{1, 16384});
  r.read("fx_px", c.fx_px, Range::positive());
  r.read("fy_px", c.fy_px, Range::positive());
  r.read("cx_px", c.cx_px);
  r.read("cy_px", c.cy_px);
  r.read("min_range_m", c.min_range_m, Range::non_negative());
  r.read("max_range_m", c.max_range_m, Range::positive());
  if (c.max_range_m <= c.min_range_m) r.fail("max_range_m", "a range greater than min_range_m");
  r.read("noise", noise.enabled);
  r.read("noise_sigma_base_m", noise.sigma_base_m, Range::non_negative());
  r.read("noise_sigma_quadratic_per_m2", noise.sigma_quadratic_per_m2, Range::non_negative());
  r.finish();
}

void read_timing(YamlReader& r, TimingConfig& t) {
  r.read("t_map_s", t.t_map_s, Range::positive());
  r.read("t_plan_prior_s", t.t_plan_prior_s, Range::positive());
  r.read("d_map_me", t.d_map_me, Range::positive());
  r.read("plan_queue_k", t.plan_queue_k, Range{1, 64});
  std::string mode = t.mode == TimingMode::kModeled ? "modeled" : "measured";
  r.read_choice("mode", mode, {"measured", "modeled"});
  t.mode = mode == "modeled" ? TimingMode::kModeled : TimingMode::kMeasured;
  r.read("modeled_update_s", t.modeled_update_s, Range::positive());
  r.read("ewma_alpha", t.ewma_alpha, Range{0.0, 1.0, true});
  r.finish();
}

void read_limits(YamlReader& r, LimitsConfig& l) {
  r.read("max_iterations", l.max_iterations);
  r.read("max_virtual_time_s", l.max_virtual_time_s, Range::non_negative());
  r.read("max_wall_time_s", l.max_wall_time_s, Range::non_negative());
  r.finish();
}

void read_output(YamlReader& r, OutputConfig& o) {
  r.read("metrics_every_iterations", o.metrics_every_iterations, Range{1, 1000000});
  r.read("ground_truth_free_voxel_m", o.ground_truth_free_voxel_m, Range::non_negative());
  r.finish();
}

void read_arm(YamlReader& r, ArmRunConfig& a) {
  r.read("sphere_padding_m", a.sphere_padding_m, Range::non_negative());
  r.read("initial_free_margin_m", a.initial_free_margin_m, Range::non_negative());
  r.read("self_filter_margin_m", a.self_filter_margin_m, Range::non_negative());
  r.read("ik_restarts", a.ik_restarts, Range{0, 10000});
  r.read("ik_keeps_seed_roll", a.ik_keeps_seed_roll);
  r.read("dynamics", a.dynamics);
  if (auto p = r.optional_child("plant")) {
    sim::ArmPlantConfig& c = a.plant;
    p->read("step_s", c.step_s, Range::positive());
    p->read("control_period_s", c.control_period_s, Range::positive());
    p->read("kp_per_s2", c.kp_per_s2, Range::non_negative());
    p->read("kd_per_s", c.kd_per_s, Range::non_negative());
    p->read("gravity_mps2", c.gravity_mps2, Range::non_negative());
    if (c.step_s > c.control_period_s) p->fail("step_s", "a step no longer than control_period_s");
    p->finish();
  }
  r.read("observable_batch", a.observable_batch, Range{1, 1000000});
  r.read("observable_min_gain", a.observable_min_gain, Range{0.0, 1.0, true});
  r.read("observable_max_configurations", a.observable_max_configurations, Range{1, 10000000});
  r.finish();
}

void read_object_modeling(YamlReader& r, ObjectModelingRunConfig& o) {
  std::string background;
  r.read("background_map", background);
  if (!background.empty()) o.background_map = r.resolve_path(background);
  // A probability strictly inside (above, 1).
  auto read_probability = [&](const char* key, double& value, double above = 0.0) {
    const std::string expected =
        above > 0.0 ? "a probability in (0.5, 1)" : "a probability in (0, 1)";
    if (r.read(key, value, Range{above, 1.0, true}) && value >= 1.0) r.fail(key, expected);
  };
  object_modeling::ChangeDetectionConfig& d = o.component.detection;
  r.read("surface_sigma_voxels", d.surface_sigma_voxels, Range::non_negative());
  r.read("min_cos", d.min_cos, Range{0.0, 1.0, true});
  read_probability("prior_added", d.prior_added);
  read_probability("prior_removed", d.prior_removed);
  if (d.prior_added + d.prior_removed >= 1.0)
    r.fail("prior_removed", "a prior whose sum with prior_added is below 1");
  r.read("pixel_stride", d.pixel_stride, Range{1, 16});
  r.read("silhouette_tolerance_voxels", d.silhouette_tolerance_voxels, Range{0.0, 8.0});
  r.read("same_sigmas", d.same_sigmas, Range::positive());
  object_modeling::ChangeGridConfig& g = o.component.grid;
  r.read("band_sigmas", g.band_sigmas, Range::positive());
  read_probability("max_frame_probability", g.max_frame_probability, 0.5);
  r.read("max_logodds", g.max_logodds, Range::positive());
  object_modeling::SegmentationConfig& s = o.component.segmentation;
  read_probability("likely_changed_probability", s.likely_changed_probability);
  r.read("min_object_area_m2", s.min_object_area_m2, Range::non_negative());
  r.read("min_background_clearance_voxels", s.min_background_clearance_voxels, Range{0.0, 4.0});
  r.read("min_removed_width_voxels", s.min_removed_width_voxels, Range{0.0, 8.0});
  r.read("attribution_voxels", o.component.models.attribution_voxels, Range{0, 8});
  r.read("geodesic_max_distance_m", o.geodesic_max_distance_m, Range::positive());
  r.finish();
}

void read_realtime(YamlReader& r, RealtimeConfig& rt) {
  r.read("lock_memory", rt.lock_memory);
  if (auto threads = r.optional_child("threads")) {
    for (const std::string& name : realtime_component_names()) {
      auto t = threads->optional_child(name);
      if (!t) continue;
      ThreadSettings s;
      t->read("fifo_priority", s.fifo_priority, Range{0, 99});
      t->read("cpu", s.cpu, Range{-1, 1023});
      t->read("deadline_s", s.deadline_s, Range::non_negative());
      t->read("stall_timeout_s", s.stall_timeout_s, Range::non_negative());
      int max_overruns = 0;
      t->read("max_consecutive_overruns", max_overruns, Range{0, 1000000});
      s.max_consecutive_overruns = static_cast<std::uint32_t>(max_overruns);
      t->finish();
      rt.threads[name] = s;
    }
    threads->finish();
  }
  r.finish();
}

}  // namespace

const std::vector<std::string>& realtime_component_names() {
  static const std::vector<std::string> names = {"robot_input",    "mapping",   "object_modeling",
                                                 "view_selection", "execution", "robot_command",
                                                 "monitor",        "viewer",    "camera"};
  return names;
}

runtime::ScheduleConfig RealtimeConfig::schedule(const std::string& component,
                                                 runtime::ScheduleConfig base) const {
  if (const auto it = threads.find(component); it != threads.end()) {
    base.fifo_priority = it->second.fifo_priority;
    base.cpu = it->second.cpu;
    base.deadline_s = it->second.deadline_s;
    base.stall_timeout_s = it->second.stall_timeout_s;
    base.max_consecutive_overruns = it->second.max_consecutive_overruns;
  }
  return base;
}

const std::filesystem::path& RunConfig::require_scene() const {
  if (scene.empty()) throw ConfigError(file.string() + ": scene: expected a scene file");
  return scene;
}

RunConfig load_run_config(const std::filesystem::path& file,
                          const std::vector<std::string>& overrides) {
  YamlReader parsed = YamlReader::from_file(file);
  YAML::Node doc = parsed.node();
  for (const std::string& o : overrides) apply_override(doc, o);
  YamlReader r(doc, file.string());

  RunConfig c;
  c.file = file;
  c.name = file.stem().string();
  c.effective_yaml = "# " + file.string();
  for (const std::string& o : overrides) c.effective_yaml += " --set " + o;
  c.effective_yaml += '\n';
  c.effective_yaml += YAML::Dump(doc);
  c.effective_yaml += '\n';
  std::string scene;
  r.read("scene", scene);  // vantage_controller has none: the real world is its scene
  if (!scene.empty()) c.scene = r.resolve_path(scene);
  r.read_choice("robot", c.robot, {"free_flyer", "arm"});
  r.read("robot_radius_m", c.robot_radius_m, Range::positive());
  if (c.robot == "arm") {
    std::string description;
    r.require("robot_description", description);
    c.arm.description = r.resolve_path(description);
    r.read("robot_camera_link", c.arm.camera_link);
    YamlReader base = r.child("robot_base_pose");
    c.arm.T_W_base = read_pose(base);
    base.finish();
    r.require("robot_start_configuration", c.arm.start_configuration);
    if (auto a = r.optional_child("arm")) read_arm(*a, c.arm);
  } else {
    for (const char* key : {"robot_description", "robot_camera_link", "robot_base_pose",
                            "robot_start_configuration", "arm"}) {
      if (r.has(key)) r.fail(key, "no such key for this robot (it applies to robot: arm only)");
    }
  }
  r.read("valuation", c.valuation);
  {
    const auto names = view_selection::ValuationRegistry::instance().names();
    bool known = false;
    std::string list;
    for (const auto& n : names) {
      known = known || n == c.valuation;
      list += (list.empty() ? "" : " | ") + n;
    }
    if (!known) r.fail("valuation", "one of " + list);
  }
  std::string executor = "stepped";
  r.read_choice("executor", executor, {"stepped", "threaded"});
  c.executor = executor == "threaded" ? ExecutorKind::kThreaded : ExecutorKind::kStepped;
  r.read("seed", c.seed);
  r.read("initial_free_cube_m", c.initial_free_cube_m, Range::positive());
  if (auto m = r.optional_child("map")) {
    c.map_bounds_given = m->has("bounds_min_m") && m->has("bounds_max_m");
    c.map = mapping::read_map_config(*m);
  }
  if (auto cam = r.optional_child("camera")) read_camera(*cam, c.camera, c.noise);
  if (auto vs = r.optional_child("view_selection")) c.view_selection.read(*vs);
  if (auto vo = r.optional_child("valuation_options")) c.valuation_options.read(*vo);
  if (auto om = r.optional_child("object_modeling")) read_object_modeling(*om, c.object_modeling);
  if (auto t = r.optional_child("timing")) read_timing(*t, c.timing);
  if (auto l = r.optional_child("limits")) read_limits(*l, c.limits);
  if (auto o = r.optional_child("output")) read_output(*o, c.output);
  if (auto t = r.optional_child("telemetry")) {
    c.telemetry.read(*t);
#ifndef VANTAGE_WITH_DDS
    if (c.telemetry.enabled) t->fail("enabled", "false (this build has no Cyclone DDS)");
#endif
  }
  if (auto io = r.optional_child("robot_io")) c.robot_io.read(*io);
  if (auto rt = r.optional_child("realtime")) read_realtime(*rt, c.realtime);
  r.finish();
  for (double s : c.view_selection.standoffs_m) {
    if (s < c.camera.min_range_m || s > c.camera.max_range_m) {
      YamlReader(doc, file.string(), "")
          .fail("view_selection", "standoffs_m inside the camera's range");
    }
  }
  return c;
}

}  // namespace vantage::controller
