// The components' configs of a run config, as `vantage run` and vantage_controller both build
// them: view selection (with the run's timing), its valuation, and object modeling (the
// background map loaded and checked against the run's map).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "vantage/controller/run_config.hpp"
#include "vantage/object_modeling/change_detection.hpp"
#include "vantage/object_modeling/object_modeling_component.hpp"
#include "vantage/runtime/graph.hpp"
#include "vantage/view_selection/view_selection_component.hpp"

namespace vantage::controller {

view_selection::ViewSelectionComponentConfig make_view_selection_config(const RunConfig& config);
// The registered valuation config.valuation, seeded with config.seed.
std::unique_ptr<view_selection::Valuation> make_valuation(const RunConfig& config);

struct ObjectModelingSetup {
  std::shared_ptr<const object_modeling::BackgroundModel> background;  // null: object modeling off
  object_modeling::ObjectModelingComponentConfig config;
};
// With object_modeling.background_map: the map loaded and checked against `map` (throws
// std::runtime_error naming the file when it does not match), the detector's noise model the
// camera's, the change grid over `map`'s voxels and bounds.
ObjectModelingSetup make_object_modeling(const RunConfig& config, const mapping::MapConfig& map);

// The connections every closed loop has, between components named mapping, view_selection,
// execution and (with_objects) object_modeling: `frames` (an output port, "camera.frames" or
// "robot_input.frames") into mapping and object modeling (capacity 2, oldest dropped), the map
// into view selection and object modeling, objects into view selection, execution's feedback
// into view selection, and the plan queue (capacity k, refused when full).
// Adds components and connections to a closed loop's graph before it is built: benchmark probes,
// tests' injected faults. The loop's components are named as in docs/architecture.md.
using GraphExtension = std::function<void(runtime::GraphBuilder&)>;

void connect_closed_loop(runtime::GraphBuilder& b, const std::string& frames, int plan_queue_k,
                         bool with_objects);

}  // namespace vantage::controller
