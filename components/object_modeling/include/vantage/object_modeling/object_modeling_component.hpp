// ObjectModelingComponent: the runtime component of paper fig. 2's object modeling. Fed by the
// camera's frames and the map's snapshots, it detects change against the background map in
// every frame, fuses it in the change grid, integrates the pixels attributed to objects in their
// models (ObjectModelMap), and after each frame segments the current map's mesh into objects,
// each with its model; it publishes the result as a latest-value ObjectSnapshot that view
// selection and the monitor read.
//
// Ports:
//   frames   (queue input, DepthFramePtr): the same frames mapping gets (wire with
//            OverflowPolicy::kDropOldest: when the component falls behind, the newest matter).
//   map      (latest input, MapSnapshotPtr): the map to segment.
//   objects  (output, ObjectSnapshotPtr): after every frame.
// step() handles one frame per call and returns false when none is queued. Frames with no
// pose or a bad image are skipped (counted). The map is re-meshed incrementally (only what
// changed since the last snapshot it saw).
// Thread safety: stepped by one thread at a time; the snapshots it publishes are immutable.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/object_modeling/change_detection.hpp"
#include "vantage/object_modeling/change_grid.hpp"
#include "vantage/object_modeling/object_model_map.hpp"
#include "vantage/object_modeling/object_segmentation.hpp"
#include "vantage/runtime/component.hpp"

namespace vantage::object_modeling {

// What object modeling knows after a frame.
struct ObjectSnapshot {
  double stamp_s = 0.0;                // the frame's stamp
  std::uint64_t frames = 0;            // frames fused
  std::uint64_t map_integrations = 0;  // frames in the map that was segmented
  ChangeGridSnapshot grid;             // the fused change evidence (p_added / p_removed)
  std::vector<ObjectModel> objects;    // by id, each with its model
  std::size_t likely_changed_triangles = 0;
  std::size_t map_triangles = 0;  // triangles of the segmented map mesh
  // Last frame's change image counts.
  std::size_t added_pixels = 0;
  std::size_t removed_pixels = 0;
  std::size_t evidence_pixels = 0;
  // Wall time of this frame's change detection, fusion, and re-meshing with segmentation and the
  // object models, s.
  double detect_s = 0.0;
  double fuse_s = 0.0;
  double segment_s = 0.0;
};
using ObjectSnapshotPtr = std::shared_ptr<const ObjectSnapshot>;

struct ObjectModelingComponentConfig {
  ChangeDetectionConfig detection;
  ChangeGridConfig grid;
  SegmentationConfig segmentation;
  ObjectModelConfig models;
};

struct ObjectModelingStats {
  std::uint64_t frames = 0;
  std::uint64_t frames_skipped = 0;  // no map yet, or a frame with a bad size
  double last_detect_s = 0.0;        // change detection of the last frame (wall)
  double last_fuse_s = 0.0;          // fusing it in the grid
  double last_segment_s = 0.0;       // re-meshing, segmenting, the object models
  double total_detect_s = 0.0;
  double total_fuse_s = 0.0;
  double total_segment_s = 0.0;
};

class ObjectModelingComponent final : public runtime::Component {
 public:
  // Throws std::invalid_argument for a bad config or a null background.
  ObjectModelingComponent(std::shared_ptr<const BackgroundModel> background,
                          const ObjectModelingComponentConfig& config);

  bool step(runtime::Context& context) override;

  const ObjectModelingStats& stats() const { return stats_; }
  // The latest snapshot published (null before the first frame), on the stepping thread.
  const ObjectSnapshotPtr& latest() const { return latest_; }
  const BackgroundModel& background() const { return detector_.background(); }
  // The removed regions of the background as the grid and the latest map say now.
  std::vector<MeshRegion> removed_regions() const;
  // The map mesh of the latest segmentation, and per triangle its object (an index into
  // latest()->objects, -1 for none).
  const mapping::LabeledMesh& mesh() const { return mesher_.mesh(); }
  const std::vector<std::int32_t>& triangle_object() const { return triangle_object_; }

  runtime::InputPort<DepthFramePtr>& frames =
      add_input<DepthFramePtr>("frames", runtime::kRequired);
  runtime::InputPort<std::shared_ptr<const mapping::MapSnapshot>>& map =
      add_latest_input<std::shared_ptr<const mapping::MapSnapshot>>("map");
  runtime::OutputPort<ObjectSnapshotPtr>& objects = add_output<ObjectSnapshotPtr>("objects");

 private:
  ChangeDetector detector_;
  ChangeGrid grid_;
  ObjectSegmenter segmenter_;
  ObjectModelMap models_;
  mapping::IncrementalMesher mesher_;
  std::shared_ptr<const mapping::MapSnapshot> map_;
  ObjectSnapshotPtr latest_;
  std::vector<std::int32_t> triangle_object_;
  ObjectModelingStats stats_;
};

}  // namespace vantage::object_modeling
