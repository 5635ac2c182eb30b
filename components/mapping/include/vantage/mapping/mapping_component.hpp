// The mapping component (paper §4: mapping runs in its own thread). Takes depth frames from a
// drop_oldest ring, integrates each into the TSDF map and publishes an immutable MapSnapshot
// through a latest slot after every integration. Readers hold snapshots as long as they like;
// mapping never waits for them.
//
// Ports: "frames" (queue input of DepthFramePtr: connect with the drop_oldest policy, so a slow
// mapper skips to the newest frames), "map" (output of std::shared_ptr<const MapSnapshot>).
// A frame with an invalid pose or depth image is a fault: the step throws with the one-line
// reason (the executor stops the run and names this component).
// Thread safety: stepped by one executor thread.
#pragma once

#include <memory>

#include "vantage/common/camera.hpp"
#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/runtime/component.hpp"

namespace vantage::mapping {

struct MappingComponentConfig {
  MapConfig map;
  FreeRegion initial_free;  // carved before the first frame (paper §7)
};

class MappingComponent final : public runtime::Component {
 public:
  explicit MappingComponent(const MappingComponentConfig& config);

  bool step(runtime::Context& context) override;

  runtime::InputPort<DepthFramePtr>& frames = add_input<DepthFramePtr>("frames");
  runtime::OutputPort<std::shared_ptr<const MapSnapshot>>& map =
      add_output<std::shared_ptr<const MapSnapshot>>("map");

  const TsdfMap& tsdf() const { return map_; }
  const IntegrationResult& last_integration() const { return last_; }

 private:
  TsdfMap map_;
  IntegrationResult last_;
};

}  // namespace vantage::mapping
