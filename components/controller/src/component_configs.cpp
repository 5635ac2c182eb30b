#include "vantage/controller/component_configs.hpp"

#include "vantage/mapping/map_file.hpp"

namespace vantage::controller {

view_selection::ViewSelectionComponentConfig make_view_selection_config(const RunConfig& config) {
  view_selection::ViewSelectionComponentConfig vs;
  vs.selection = config.view_selection;
  vs.t_map_s = config.timing.t_map_s;
  vs.t_plan_prior_s = config.timing.t_plan_prior_s;
  vs.ewma_alpha = config.timing.ewma_alpha;
  vs.d_map_me = config.timing.d_map_me;
  vs.plan_queue_k = config.timing.plan_queue_k;
  vs.modeled_timing = config.timing.mode == TimingMode::kModeled;
  vs.modeled_update_s = config.timing.modeled_update_s;
  vs.camera = config.camera;
  vs.geodesic.max_distance_m = config.object_modeling.geodesic_max_distance_m;
  vs.likely_changed_probability =
      config.object_modeling.component.segmentation.likely_changed_probability;
  return vs;
}

std::unique_ptr<view_selection::Valuation> make_valuation(const RunConfig& config) {
  return view_selection::ValuationRegistry::instance().create(
      config.valuation, {config.seed, config.camera, config.valuation_options});
}

ObjectModelingSetup make_object_modeling(const RunConfig& config, const mapping::MapConfig& map) {
  ObjectModelingSetup om;
  om.config = config.object_modeling.component;
  if (!config.object_modeling.enabled()) return om;
  const auto& path = config.object_modeling.background_map;
  mapping::MapSnapshot loaded = mapping::read_map_file(path);
  mapping::check_map_matches(path, loaded, map);
  om.background = std::make_shared<const object_modeling::BackgroundModel>(std::move(loaded));
  om.config.detection.noise = config.noise;  // the camera's model (on or off in a simulation)
  om.config.grid.voxel_size_m = map.voxel_size_m;
  om.config.grid.bounds_m = map.bounds_m;
  return om;
}

void connect_closed_loop(runtime::GraphBuilder& b, const std::string& frames, int plan_queue_k,
                         bool with_objects) {
  const runtime::ConnectionOptions latest_frames{.capacity = 2,
                                                 .policy = runtime::OverflowPolicy::kDropOldest};
  if (with_objects) {
    b.connect(frames, "object_modeling.frames", latest_frames);
    b.connect("mapping.snapshot", "object_modeling.map");
    b.connect("object_modeling.objects", "view_selection.objects");
  }
  b.connect(frames, "mapping.frames", latest_frames);
  b.connect("mapping.snapshot", "view_selection.map");
  b.connect("execution.feedback", "view_selection.feedback");
  b.connect("view_selection.plans", "execution.plans",
            {.capacity = static_cast<std::size_t>(plan_queue_k),
             .policy = runtime::OverflowPolicy::kReject});
}

}  // namespace vantage::controller
