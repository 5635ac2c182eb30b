#include "vantage/mapping/mapping_component.hpp"

#include <stdexcept>
#include <string>

namespace vantage::mapping {

MappingComponent::MappingComponent(const MappingComponentConfig& config) : map_(config.map) {
  if (!config.initial_free.empty()) map_.carve_free(config.initial_free);
}

bool MappingComponent::step(runtime::Context&) {
  DepthFramePtr frame;
  if (!frames.try_pop(frame) || frame == nullptr) return false;
  last_ = map_.integrate(*frame);
  if (!last_.ok()) {
    throw std::runtime_error("frame " + std::to_string(frame->sequence) + ": " +
                             std::string(to_string(last_.status)));
  }
  (void)map.try_push(std::make_shared<const MapSnapshot>(map_.snapshot()));
  return true;
}

}  // namespace vantage::mapping
