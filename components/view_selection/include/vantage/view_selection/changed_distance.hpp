// D_m of paper eq. 5 on view selection's labeled mesh: the triangles object modeling's change
// grid calls likely changed, the geodesic distance of every triangle to the nearest of them (heat
// method, within the geodesic's range; ObjectContext bounds it by straight lines beyond), and the
// paper's §7.3 score, the frontier triangles within near_distance_m of them.
//
//   ChangedDistanceField field(geodesic_config, 0.6);
//   field.update(mesh, object_snapshot->grid, 0.03);   // after each re-mesh or new snapshot
//   selector.update({..., &field.context()});           // valid until the next update()
//
// Thread safety: one thread at a time; context() points into this object.
#pragma once

#include <cstdint>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/object_modeling/change_grid.hpp"
#include "vantage/object_modeling/geodesic.hpp"
#include "vantage/view_selection/valuation.hpp"

namespace vantage::view_selection {

class ChangedDistanceField {
 public:
  // likely_changed_probability: object modeling's threshold on p_added (paper: 0.6).
  ChangedDistanceField(const object_modeling::HeatGeodesicsConfig& geodesic,
                       double likely_changed_probability);

  // Labels `mesh`'s likely-changed triangles from `grid`, computes D_m of every triangle (the
  // geodesic caches of the previous mesh are reused where it allows) and the §7.3 score: frontier
  // triangles with D_m <= near_distance_m (m).
  void update(const mapping::LabeledMesh& mesh, const object_modeling::ChangeGridSnapshot& grid,
              double near_distance_m);

  // For ValuationInput::objects, over the mesh of the last update().
  const ObjectContext& context() const { return context_; }
  // Per mesh triangle: the geodesic distance (m) to the nearest likely-changed triangle; +inf
  // beyond the geodesic's range or when none is likely changed.
  const std::vector<double>& distance_m() const { return distance_m_; }
  std::int64_t likely_changed_triangles() const { return likely_changed_; }
  std::int64_t near_changed_frontier() const { return near_changed_frontier_; }

 private:
  object_modeling::HeatGeodesics geodesics_;
  double likely_changed_probability_;
  double max_distance_m_;
  std::vector<double> distance_m_;
  std::vector<Vec3> changed_centroids_W_;
  std::vector<std::uint32_t> changed_triangles_;
  ObjectContext context_;
  std::int64_t likely_changed_ = -1;
  std::int64_t near_changed_frontier_ = -1;
};

}  // namespace vantage::view_selection
