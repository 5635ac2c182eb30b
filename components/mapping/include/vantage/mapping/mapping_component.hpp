// MappingComponent: the runtime component that owns the TSDF map.
//
// Ports:
//   frames   (queue input, DepthFramePtr): depth frames with their poses. Wire it with
//            OverflowPolicy::kDropOldest (sensor frames: the newest matter; drops are counted by
//            the port).
//   snapshot (output, MapSnapshotPtr): after every integrated frame, an immutable MapSnapshot.
//            Consumers connect latest inputs (LatestSlot): they always get the newest complete
//            map and never make the mapper wait.
// step() integrates one frame per call and returns false when no frame is queued. A frame with an
// invalid pose or image is rejected (counted in stats(), reason in last_error()) and not
// published; step never throws for bad frames. The initial free region is carved at construction
// (and is part of the first snapshot, published by the first step even without a frame).
// Thread safety: as every component, stepped by one thread at a time; stats() may be read from
// the stepping thread only.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>

#include "vantage/common/camera.hpp"
#include "vantage/mapping/map_config.hpp"
#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/runtime/component.hpp"

namespace vantage::mapping {

using MapSnapshotPtr = std::shared_ptr<const MapSnapshot>;

struct MappingComponentConfig {
  MapConfig map;
  FreeRegion initial_free;  // carved before the first frame (e.g. FreeRegion::cube(start, 0.4))
};

struct MappingStats {
  std::uint64_t frames_integrated = 0;
  std::uint64_t frames_rejected = 0;
  std::uint64_t snapshots_published = 0;
  double last_integrate_s = 0.0;  // wall time of the last integration
  IntegrationResult last_result;
};

class MappingComponent final : public runtime::Component {
 public:
  // Throws std::invalid_argument for a bad MapConfig.
  explicit MappingComponent(const MappingComponentConfig& config);

  bool step(runtime::Context& context) override;

  const MappingStats& stats() const { return stats_; }
  std::string_view last_error() const { return last_error_; }
  const TsdfMap& map() const { return map_; }
  // A snapshot of the map as it is now, every integrated frame included: what step() publishes,
  // and what the owner takes once the run has ended (never while a thread steps the component).
  MapSnapshotPtr make_snapshot() { return std::make_shared<const MapSnapshot>(map_.snapshot()); }

  runtime::InputPort<DepthFramePtr>& frames =
      add_input<DepthFramePtr>("frames", runtime::kRequired);
  runtime::OutputPort<MapSnapshotPtr>& snapshot = add_output<MapSnapshotPtr>("snapshot");

 private:
  TsdfMap map_;
  MappingStats stats_;
  std::string_view last_error_;
  bool published_initial_ = false;
};

}  // namespace vantage::mapping
