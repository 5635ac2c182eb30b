#include "vantage/object_modeling/object_modeling_component.hpp"

#include <chrono>
#include <stdexcept>

namespace vantage::object_modeling {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

ObjectModelingComponent::ObjectModelingComponent(std::shared_ptr<const BackgroundModel> background,
                                                 const ObjectModelingComponentConfig& config)
    : detector_(std::move(background), config.detection),
      grid_(config.grid),
      segmenter_(config.segmentation),
      models_(detector_.background().map().config(), config.models),
      // One thread: the component runs beside mapping and view selection.
      mesher_(1) {}

bool ObjectModelingComponent::step(runtime::Context& context) {
  if (const auto view = map.read(); view.value != nullptr && view.is_new) map_ = *view.value;
  DepthFramePtr frame;
  if (!frames.try_pop(frame) || !frame) return false;
  if (frame->depth_m.size() != frame->intrinsics.pixel_count()) {
    ++stats_.frames_skipped;
    return true;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const ChangeImage& image = detector_.detect(*frame);
  stats_.last_detect_s = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  grid_.integrate(*frame, image);
  stats_.last_fuse_s = seconds_since(t1);

  auto snapshot = std::make_shared<ObjectSnapshot>();
  snapshot->stamp_s = frame->stamp_s;
  snapshot->frames = grid_.frames();
  snapshot->grid = grid_.snapshot();
  snapshot->added_pixels = image.added_pixels;
  snapshot->removed_pixels = image.removed_pixels;
  snapshot->evidence_pixels = image.evidence_pixels;
  const auto t2 = std::chrono::steady_clock::now();
  // The pixels of the objects found after the previous frame (and of what is new in this one).
  (void)models_.integrate(*frame, image);
  if (map_) {
    const mapping::LabeledMesh& mesh = mesher_.update(*map_);
    Segmentation s = segmenter_.segment(mesh, snapshot->grid, detector_.background().map());
    models_.update_models(s.objects);
    snapshot->objects = std::move(s.objects);
    triangle_object_ = std::move(s.triangle_object);
    snapshot->likely_changed_triangles = s.likely_changed_triangles;
    snapshot->map_triangles = mesh.size();
    snapshot->map_integrations = map_->integration_count();
  }
  stats_.last_segment_s = seconds_since(t2);
  snapshot->detect_s = stats_.last_detect_s;
  snapshot->fuse_s = stats_.last_fuse_s;
  snapshot->segment_s = stats_.last_segment_s;
  ++stats_.frames;
  stats_.total_detect_s += stats_.last_detect_s;
  stats_.total_fuse_s += stats_.last_fuse_s;
  stats_.total_segment_s += stats_.last_segment_s;
  if (context.modeled_duration_s() < 0.0)
    context.report_duration_s(stats_.last_detect_s + stats_.last_fuse_s + stats_.last_segment_s);
  latest_ = snapshot;
  (void)objects.try_push(std::move(snapshot));
  return true;
}

std::vector<MeshRegion> ObjectModelingComponent::removed_regions() const {
  if (!latest_ || !map_) return {};
  return segmenter_.removed_regions(detector_.background(), latest_->grid, *map_);
}

}  // namespace vantage::object_modeling
