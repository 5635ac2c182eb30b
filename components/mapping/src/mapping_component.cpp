#include "vantage/mapping/mapping_component.hpp"

#include <chrono>

namespace vantage::mapping {

MappingComponent::MappingComponent(const MappingComponentConfig& config) : map_(config.map) {
  map_.carve_free(config.initial_free);
}

bool MappingComponent::step(runtime::Context& context) {
  DepthFramePtr frame;
  if (!frames.try_pop(frame) || !frame) {
    if (published_initial_) return false;
    published_initial_ = true;
    (void)snapshot.try_push(make_snapshot());
    ++stats_.snapshots_published;
    context.report_duration_s(0.0);  // publishing the carve is not a mapping iteration
    return true;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const IntegrationResult r = map_.integrate(*frame);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats_.last_result = r;
  stats_.last_integrate_s = dt;
  // A configured (modeled) duration stands for T_map, the paper's mapping iteration; without
  // one, the step lasts what the integration took.
  if (context.modeled_duration_s() < 0.0) context.report_duration_s(dt);
  if (!r.ok()) {
    ++stats_.frames_rejected;
    last_error_ = to_string(r.status);
    return true;
  }
  ++stats_.frames_integrated;
  published_initial_ = true;
  (void)snapshot.try_push(make_snapshot());
  ++stats_.snapshots_published;
  return true;
}

}  // namespace vantage::mapping
