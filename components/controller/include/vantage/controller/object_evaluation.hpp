// Object segmentation against the simulated scene's truth (paper §7.3): the scene's `moved: true`
// solids are what changed; solids in contact form one group (change detection alone cannot split
// them), and each group should be found as exactly one object.
//
// - An object belongs to the group on whose solids (inflated by tolerance_m) most of its surface
//   area lies; it is spurious when less than half of it lies on any group's solids.
// - precision of a group's object: the fraction of its area on the group's solids;
//   recall: of the group's observable ground-truth samples that the map observed, the fraction
//   within tolerance_m of the object's mesh; model coverage: the same over all of the group's
//   observable samples (how much of what could be seen the model holds).
// The worst group counts (a group found by no object gives 0 for all three); with several objects
// on one group, the one with the most area is its model.
// Frames: world, metres. Thread safety: pure functions.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "vantage/object_modeling/object_segmentation.hpp"
#include "vantage/sim/ground_truth.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::controller {

// Groups of moved solids in contact (bounds within contact_m of each other), each a list of
// scene object indices in scene order; groups in order of their first solid.
std::vector<std::vector<int>> moved_groups(const sim::Scene& scene, double contact_m = 0.002);

struct ObjectEvaluation {
  std::size_t groups_expected = 0;
  std::size_t groups_found_once = 0;  // groups with exactly one object
  std::size_t groups_missed = 0;      // groups with none
  std::size_t objects_spurious = 0;
  double worst_precision = 0.0;
  double worst_recall = 0.0;
  double worst_model_coverage = 0.0;
  std::vector<int> object_group;  // per object: its group index, -1 spurious
};

// `observed(point, normal)`: whether the final map observed a ground-truth sample
// (mapping::make_observed_predicate).
ObjectEvaluation evaluate_objects(const sim::Scene& scene,
                                  const std::vector<sim::SurfaceSample>& observable_samples,
                                  const std::vector<object_modeling::ObjectModel>& objects,
                                  const std::function<bool(const Vec3&, const Vec3&)>& observed,
                                  double tolerance_m);

}  // namespace vantage::controller
