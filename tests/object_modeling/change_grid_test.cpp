#include "vantage/object_modeling/change_grid.hpp"

#include <gtest/gtest.h>

#include "change_scenes.hpp"

namespace vantage::object_modeling {
namespace {

using testing::background_of;
using testing::floor_view;
using testing::look_at;
using testing::render;
using testing::room;
using testing::table_view;

ChangeGridConfig grid_config() {
  ChangeGridConfig c;
  c.voxel_size_m = 0.04;
  c.bounds_m = {Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 2.0)};
  return c;
}

// Views of the table and the floor box from a few places (noisy frames, distinct seeds).
std::vector<Isometry3> views() {
  std::vector<Isometry3> v = {table_view(), floor_view()};
  for (double a : {-0.4, 0.0, 0.4})
    v.push_back(
        look_at(Vec3(0.3 + 1.0 * std::sin(a), 0.3 - 1.0 * std::cos(a), 1.3), Vec3(0.3, 0.3, 0.75)));
  for (double a : {-0.5, 0.0, 0.5})  // the floor box from its -x, -y side, and from above
    v.push_back(look_at(
        testing::kRemovedBoxCenter + Vec3(-0.6 * std::sin(a + 0.8), -0.6 * std::cos(a + 0.8), 0.8),
        testing::kRemovedBoxCenter));
  return v;
}

class ChangeGridTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { background_ = background_of(room(false, true)); }
  static void TearDownTestSuite() { background_.reset(); }
  // Detects and fuses the views of `scene` into `grid`.
  static void observe(ChangeGrid& grid, const sim::Scene& scene, int rounds = 1) {
    ChangeDetector detector(background_, ChangeDetectionConfig{});
    std::uint64_t seed = 1;
    for (int r = 0; r < rounds; ++r)
      for (const Isometry3& T : views()) {
        const DepthFrame f = render(scene, T, /*noise=*/true, seed++);
        grid.integrate(f, detector.detect(f));
      }
  }
  static std::shared_ptr<const BackgroundModel> background_;
};
std::shared_ptr<const BackgroundModel> ChangeGridTest::background_;

// Points on the faces of an axis-aligned box (not the bottom), more than a background voxel
// (4 cm) from its edges and above what it stands on: nearer, a change hides in the background
// map's own uncertainty and in the detector's silhouette window.
std::vector<Vec3> box_face_points(const Vec3& center, const Vec3& size) {
  std::vector<Vec3> points;
  const Vec3 h = 0.5 * size;
  for (double a : {-0.2, 0.0, 0.2})
    for (double b : {0.0, 0.5}) {
      points.push_back(center + Vec3(a * h.x(), b * h.y(), h.z()));   // top
      points.push_back(center + Vec3(a * h.x(), -h.y(), b * h.z()));  // -y face
      points.push_back(center + Vec3(-h.x(), a * h.y(), b * h.z()));  // -x face
    }
  return points;
}

TEST_F(ChangeGridTest, AnAddedBoxBecomesLikelyChangedAndTheTableDoesNot) {
  ChangeGrid grid(grid_config());
  observe(grid, room(/*with_added=*/true, /*with_removed_box=*/true));
  const ChangeGridSnapshot s = grid.snapshot();
  EXPECT_EQ(s.frames(), views().size());
  int likely = 0, total = 0;
  for (const Vec3& p : box_face_points(testing::kAddedBoxCenter, testing::kAddedBoxSize)) {
    ++total;
    likely += s.p_added_at(p) > 0.6;
  }
  EXPECT_GE(likely, total * 8 / 10) << likely << " of " << total;
  // The table top away from the box, a wall, the floor: observed, and not changed.
  for (const Vec3& p :
       {Vec3(0.0, 0.1, 0.7), Vec3(0.6, 0.5, 0.7), Vec3(0.0, 1.0, 1.0), Vec3(-0.2, 0.5, 0.0)}) {
    ASSERT_TRUE(s.added_logodds_at(p).has_value()) << p.transpose();
    EXPECT_LT(s.p_added_at(p), 0.2) << p.transpose();
  }
  // Not seen at all: no evidence either way.
  EXPECT_FALSE(s.added_logodds_at(Vec3(0.9, -0.9, 1.9)).has_value());
  EXPECT_EQ(s.p_added_at(Vec3(0.9, -0.9, 1.9)), 0.5);
}

TEST_F(ChangeGridTest, ARemovedBoxLeavesItsBackgroundSurfaceLikelyRemoved) {
  ChangeGrid grid(grid_config());
  observe(grid, room(false, /*with_removed_box=*/false));
  const ChangeGridSnapshot s = grid.snapshot();
  int removed = 0, total = 0;
  for (const Vec3& p : box_face_points(testing::kRemovedBoxCenter, testing::kRemovedBoxSize)) {
    ++total;
    removed += s.p_removed_at(p) > 0.6;
  }
  EXPECT_GE(removed, total * 6 / 10) << removed << " of " << total;
  for (const Vec3& p : {Vec3(0.0, 0.1, 0.7), Vec3(0.0, 1.0, 1.0)})
    EXPECT_LT(s.p_removed_at(p), 0.2) << p.transpose();
  // Nothing was added.
  for (const Vec3& p : box_face_points(testing::kRemovedBoxCenter, testing::kRemovedBoxSize))
    EXPECT_LT(s.p_added_at(p), 0.6) << p.transpose();
}

TEST_F(ChangeGridTest, OneFrameCannotOverturnWhatManyFramesSaw) {
  ChangeGrid grid(grid_config());
  const sim::Scene same = room(false, true);
  observe(grid, same, /*rounds=*/2);
  const Vec3 table_top(0.0, 0.1, 0.7);
  ASSERT_LT(grid.snapshot().p_added_at(table_top), 0.05);
  // A frame that claims, wrongly and with full confidence, that every pixel changed.
  ChangeDetector detector(background_, ChangeDetectionConfig{});
  const DepthFrame f = render(same, table_view());
  ChangeImage lie = detector.detect(f);
  std::fill(lie.p_added.begin(), lie.p_added.end(), 1.0f);
  grid.integrate(f, lie);
  EXPECT_LT(grid.snapshot().p_added_at(table_top), 0.5);
}

TEST_F(ChangeGridTest, EachVoxelIsUpdatedOncePerFrame) {
  ChangeGrid grid(grid_config());
  ChangeDetectionConfig c;
  c.pixel_stride = 1;  // many pixels per voxel
  ChangeDetector detector(background_, c);
  const sim::Scene changed = room(true, true);
  const DepthFrame f = render(changed, table_view());
  const ChangeIntegrationStats first = grid.integrate(f, detector.detect(f));
  EXPECT_GT(first.added_updates, 100u);
  // Voxels are fewer than the pixels that see them.
  EXPECT_LT(first.added_updates, detector.detect(f).evidence_pixels);
  const ChangeVoxel* v = nullptr;
  grid.snapshot().layer().for_each([&](const ChangeLayer::Entry& e) {
    for (const ChangeVoxel& x : e.block->voxels)
      if (x.added_frame == 1 && !v) v = &x;
  });
  ASSERT_NE(v, nullptr);
  // One frame moves a log-odds by at most logit(max_frame_probability).
  const double step = std::log(0.95 / 0.05);
  grid.snapshot().layer().for_each([&](const ChangeLayer::Entry& e) {
    for (const ChangeVoxel& x : e.block->voxels) ASSERT_LE(std::abs(x.added_logodds), step + 1e-5);
  });
}

TEST_F(ChangeGridTest, SnapshotsDoNotChangeWhenTheGridDoes) {
  ChangeGrid grid(grid_config());
  const sim::Scene changed = room(true, true);
  ChangeDetector detector(background_, ChangeDetectionConfig{});
  const DepthFrame f1 = render(changed, table_view(), true, 1);
  grid.integrate(f1, detector.detect(f1));
  const ChangeGridSnapshot first = grid.snapshot();
  const Vec3 top = testing::kAddedBoxCenter + Vec3(0, 0, 0.5 * testing::kAddedBoxSize.z());
  const double before = first.p_added_at(top);
  for (int i = 2; i < 6; ++i) {
    const DepthFrame f = render(changed, table_view(), true, i);
    grid.integrate(f, detector.detect(f));
  }
  EXPECT_EQ(first.p_added_at(top), before);
  EXPECT_EQ(first.frames(), 1u);
  EXPECT_GT(grid.snapshot().p_added_at(top), before);
}

TEST(ChangeGridConfig, RejectsOutOfRangeValues) {
  ChangeGridConfig c;
  EXPECT_NO_THROW(c.validate());
  c.voxel_size_m = 0.0;
  EXPECT_THROW(ChangeGrid{c}, std::invalid_argument);
  c = {};
  c.max_frame_probability = 1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.bounds_m.max_m.x() = c.bounds_m.min_m.x();
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::object_modeling
