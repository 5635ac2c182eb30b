#include "vantage/view_selection/changed_distance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../object_modeling/flat_change_grid.hpp"

namespace vantage::view_selection {
namespace {

using object_modeling::testing::flat_mesh;
using object_modeling::testing::grid_with;
using object_modeling::testing::rect;

// Euclidean distance (m) in the z = 0 plane from p to the rectangle [x0, x1] x [y0, y1]: on a
// plane it is the geodesic one.
double distance_to_rect(const Vec3& p, double x0, double y0, double x1, double y1) {
  const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
  const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
  return std::hypot(dx, dy);
}

// A 40 x 40 cm plane of 1 cm cells, a 10 x 10 cm changed patch, and frontier: the column of
// cells at x in [14, 15] cm (2-3 cm beside the patch where they face it, farther elsewhere).
class ChangedDistanceFieldTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = flat_mesh(40, 0.01);
    for (mapping::TriangleInfo& info : mesh_.info) {
      const float x = info.centroid_m.x();
      if (x > 0.14f && x < 0.15f) info.label = mapping::TriangleLabel::kFrontier;
    }
  }
  mapping::LabeledMesh mesh_;
  object_modeling::HeatGeodesicsConfig geodesic_{.max_distance_m = 0.25};
};

TEST_F(ChangedDistanceFieldTest, LabelsTheChangedPatchAndMeasuresGeodesicsFromIt) {
  ChangedDistanceField field(geodesic_, 0.6);
  field.update(mesh_, grid_with({rect(0.02, 0.02, 0.12, 0.12)}, 0.4), 0.03);
  // 10 x 10 cells of two triangles, give or take the voxels on the patch's border.
  EXPECT_NEAR(static_cast<double>(field.likely_changed_triangles()), 200.0, 60.0);
  ASSERT_EQ(field.distance_m().size(), mesh_.size());
  double error = 0.0;
  int compared = 0;
  std::int64_t surely_near = 0, maybe_near = 0;
  for (std::uint32_t t = 0; t < mesh_.size(); ++t) {
    const Vec3 c = mesh_.info[t].centroid_m.cast<double>();
    const double exact = distance_to_rect(c, 0.02, 0.02, 0.12, 0.12);
    const double d = field.distance_m()[t];
    if (exact > 0.03 && exact < 0.2) {
      error += std::abs(d - exact) / exact;
      ++compared;
    }
    if (exact > 0.3) {
      EXPECT_TRUE(std::isinf(d) || d > 0.25) << t;  // beyond the range
    }
    // The valuation's D_m: the geodesic where known, a straight-line bound beyond the range.
    if (std::isfinite(d)) {
      EXPECT_EQ(field.context().distance_m(t, c), d);
    } else {
      EXPECT_GE(field.context().distance_m(t, c), 0.25);
    }
    if (mesh_.info[t].label == mapping::TriangleLabel::kFrontier) {
      // The patch's edge is known to a voxel (1 cm).
      surely_near += exact <= 0.03 - 0.012;
      maybe_near += exact <= 0.03 + 0.012;
    }
  }
  ASSERT_GT(compared, 1000);
  EXPECT_LT(error / compared, 0.15);  // the patch's edge is blurred by a voxel
  EXPECT_GE(field.near_changed_frontier(), surely_near);
  EXPECT_LE(field.near_changed_frontier(), maybe_near);
  EXPECT_GT(field.near_changed_frontier(), 0);
  EXPECT_EQ(field.context().geodesic_max_distance_m, 0.25);
}

TEST_F(ChangedDistanceFieldTest, NothingChangedIsInfinitelyFarAndScoresZero) {
  ChangedDistanceField field(geodesic_, 0.6);
  EXPECT_EQ(field.likely_changed_triangles(), -1);  // before the first update
  EXPECT_EQ(field.near_changed_frontier(), -1);
  field.update(mesh_, grid_with({}, 0.4), 0.03);
  EXPECT_EQ(field.likely_changed_triangles(), 0);
  EXPECT_EQ(field.near_changed_frontier(), 0);
  for (const double d : field.distance_m()) EXPECT_TRUE(std::isinf(d));
  const Vec3 p(0.2, 0.2, 0.0);
  EXPECT_TRUE(std::isinf(field.context().distance_m(0, p)));
}

TEST_F(ChangedDistanceFieldTest, FollowsTheGridFromUpdateToUpdate) {
  ChangedDistanceField field(geodesic_, 0.6);
  field.update(mesh_, grid_with({rect(0.02, 0.02, 0.12, 0.12)}, 0.4), 0.03);
  const std::int64_t near_first = field.near_changed_frontier();
  // The patch moves away from the frontier column: nothing is near it any more.
  field.update(mesh_, grid_with({rect(0.28, 0.28, 0.38, 0.38)}, 0.4), 0.03);
  EXPECT_GT(near_first, 0);
  EXPECT_EQ(field.near_changed_frontier(), 0);
  EXPECT_NEAR(static_cast<double>(field.likely_changed_triangles()), 200.0, 60.0);
  // A stricter threshold than the grid's p = 0.95 (log-odds 3): nothing is likely changed.
  ChangedDistanceField strict(geodesic_, 0.99);
  strict.update(mesh_, grid_with({rect(0.02, 0.02, 0.12, 0.12)}, 0.4), 0.03);
  EXPECT_EQ(strict.likely_changed_triangles(), 0);
}

}  // namespace
}  // namespace vantage::view_selection
