#include "vantage/view_selection/changed_distance.hpp"

#include <limits>

#include "vantage/object_modeling/object_segmentation.hpp"

namespace vantage::view_selection {

ChangedDistanceField::ChangedDistanceField(const object_modeling::HeatGeodesicsConfig& geodesic,
                                           double likely_changed_probability)
    : geodesics_(geodesic),
      likely_changed_probability_(likely_changed_probability),
      max_distance_m_(geodesic.max_distance_m) {}

void ChangedDistanceField::update(const mapping::LabeledMesh& mesh,
                                  const object_modeling::ChangeGridSnapshot& grid,
                                  double near_distance_m) {
  const std::vector<std::uint8_t> likely =
      object_modeling::likely_changed_triangles(mesh, grid, likely_changed_probability_);
  changed_triangles_.clear();
  changed_centroids_W_.clear();
  for (std::uint32_t t = 0; t < likely.size(); ++t) {
    if (!likely[t]) continue;
    changed_triangles_.push_back(t);
    changed_centroids_W_.push_back(mesh.info[t].centroid_m.cast<double>());
  }
  if (changed_triangles_.empty()) {
    distance_m_.assign(mesh.size(), std::numeric_limits<double>::infinity());
  } else {
    distance_m_ = geodesics_.compute(mesh, changed_triangles_).triangle_m;
  }
  likely_changed_ = static_cast<std::int64_t>(changed_triangles_.size());
  near_changed_frontier_ = 0;
  for (std::size_t t = 0; t < mesh.size(); ++t)
    near_changed_frontier_ += mesh.info[t].label == mapping::TriangleLabel::kFrontier &&
                              distance_m_[t] <= near_distance_m;
  context_ = {distance_m_, changed_centroids_W_, max_distance_m_};
}

}  // namespace vantage::view_selection
