#include "vantage/object_modeling/object_segmentation.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "change_scenes.hpp"
#include "flat_change_grid.hpp"
#include "vantage/mapping/tsdf_map.hpp"

namespace vantage::object_modeling {
namespace {

using testing::flat_mesh;
using testing::grid_with;
using testing::rect;

// The flat tests' background: the 40 cm plane was seen empty.
const mapping::MapSnapshot& empty_background() {
  static const mapping::MapSnapshot map =
      testing::background_free_over({rect(-0.1, -0.1, 0.5, 0.5)}, 0.4);
  return map;
}

TEST(ObjectSegmenter, SeparatePatchesAreSeparateObjectsWithTheirOwnMeshes) {
  const mapping::LabeledMesh mesh = flat_mesh(40, 0.01);  // 40 x 40 cm
  ObjectSegmenter segmenter({});
  const Segmentation s = segmenter.segment(
      mesh, grid_with({rect(0.02, 0.02, 0.12, 0.12), rect(0.25, 0.25, 0.35, 0.30)}, 0.4),
      empty_background());
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].id, 1u);
  EXPECT_EQ(s.objects[1].id, 2u);
  EXPECT_NEAR(s.objects[0].region.area_m2, 0.01, 0.004);  // 10 x 10 cm, give or take a voxel
  EXPECT_NEAR(s.objects[0].region.centroid_m.x(), 0.07, 0.01);
  EXPECT_NEAR(s.objects[1].region.centroid_m.y(), 0.275, 0.01);
  EXPECT_EQ(s.objects[0].map_mesh.size(), s.objects[0].region.triangles.size());
  EXPECT_LT(s.objects[0].map_mesh.vertices_m.size(), mesh.vertices_m.size());
  // Every object triangle is likely changed and points back at its object.
  for (std::size_t o = 0; o < s.objects.size(); ++o)
    for (std::uint32_t t : s.objects[o].region.triangles) {
      EXPECT_EQ(s.likely_changed[t], 1);
      EXPECT_EQ(s.triangle_object[t], static_cast<std::int32_t>(o));
    }
  // No frontier in this mesh: both objects are complete.
  EXPECT_TRUE(s.objects[0].complete());
}

TEST(ObjectSegmenter, SmallRegionsAreNoise) {
  const mapping::LabeledMesh mesh = flat_mesh(40, 0.01);
  ObjectSegmenter segmenter({});
  const Segmentation s =
      segmenter.segment(mesh, grid_with({rect(0.1, 0.1, 0.115, 0.115)}, 0.4), empty_background());
  EXPECT_GT(s.likely_changed_triangles, 0u);
  EXPECT_TRUE(s.objects.empty());
}

TEST(ObjectSegmenter, IdsStayWhileObjectsGrowMergeAndSplit) {
  const mapping::LabeledMesh mesh = flat_mesh(40, 0.01);
  ObjectSegmenter segmenter({});
  auto ids = [](const Segmentation& s) {
    std::vector<std::uint32_t> out;
    for (const ObjectModel& o : s.objects) out.push_back(o.id);
    return out;
  };
  // Two objects; the second grows: the ids stay.
  EXPECT_EQ(ids(segmenter.segment(
                mesh, grid_with({rect(0.02, 0.02, 0.10, 0.10), rect(0.25, 0.02, 0.30, 0.10)}, 0.4),
                empty_background())),
            (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(ids(segmenter.segment(
                mesh, grid_with({rect(0.02, 0.02, 0.10, 0.10), rect(0.22, 0.02, 0.36, 0.14)}, 0.4),
                empty_background())),
            (std::vector<std::uint32_t>{1, 2}));
  // A bridge joins them: one object, with the id of the one it overlaps most (the larger, 2).
  const Segmentation merged =
      segmenter.segment(mesh,
                        grid_with({rect(0.02, 0.02, 0.10, 0.10), rect(0.22, 0.02, 0.36, 0.14),
                                   rect(0.10, 0.04, 0.22, 0.06)},
                                  0.4),
                        empty_background());
  EXPECT_EQ(ids(merged), (std::vector<std::uint32_t>{2}));
  // The bridge goes: the larger part keeps 2, the other is new (3); 1 is never reused.
  const Segmentation split = segmenter.segment(
      mesh, grid_with({rect(0.02, 0.02, 0.10, 0.10), rect(0.22, 0.02, 0.36, 0.14)}, 0.4),
      empty_background());
  ASSERT_EQ(split.objects.size(), 2u);
  EXPECT_EQ(ids(split), (std::vector<std::uint32_t>{2, 3}));
  EXPECT_NEAR(split.objects[0].region.centroid_m.x(), 0.29, 0.01);  // id 2: the larger part
  // A new object far from the others gets a new id.
  const Segmentation more = segmenter.segment(
      mesh,
      grid_with(
          {rect(0.02, 0.02, 0.10, 0.10), rect(0.22, 0.02, 0.36, 0.14), rect(0.1, 0.28, 0.2, 0.38)},
          0.4),
      empty_background());
  EXPECT_EQ(ids(more), (std::vector<std::uint32_t>{2, 3, 4}));
}

TEST(ObjectSegmenter, FrontierBorderingAnObjectMakesItIncomplete) {
  mapping::LabeledMesh mesh = flat_mesh(40, 0.01);
  // The cells of column 11 are frontier: they share vertices with an object over [0.02, 0.11].
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (std::abs(mesh.info[t].centroid_m.x() - 0.115f) < 0.005f &&
        mesh.info[t].centroid_m.y() < 0.2f)
      mesh.info[t].label = mapping::TriangleLabel::kFrontier;
  ObjectSegmenter segmenter({});
  const Segmentation s =
      segmenter.segment(mesh, grid_with({rect(0.02, 0.02, 0.105, 0.12)}, 0.4), empty_background());
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_GT(s.objects[0].frontier_triangles, 10u);
  EXPECT_FALSE(s.objects[0].complete());
}

std::string describe(const std::vector<MeshRegion>& regions) {
  std::ostringstream os;
  for (const MeshRegion& r : regions)
    os << "[centroid " << r.centroid_m.transpose() << ", " << r.area_m2 << " m^2, "
       << r.triangles.size() << " triangles] ";
  return os.str();
}
std::string describe(const Segmentation& s) {
  std::vector<MeshRegion> regions;
  for (const ObjectModel& o : s.objects) regions.push_back(o.region);
  return describe(regions);
}

// Change evidence where the background saw no free space is no object: the background surface
// itself (its silhouette placed a voxel off), or where the background never looked.
TEST(ObjectSegmenter, OnlyWhatStandsInTheBackgroundsFreeSpaceIsAnObject) {
  const mapping::LabeledMesh mesh = flat_mesh(40, 0.01);
  ObjectSegmenter segmenter({});
  // The background saw the plane empty only where x < 0.2.
  const mapping::MapSnapshot background =
      testing::background_free_over({rect(-0.1, -0.1, 0.2, 0.5)}, 0.4);
  const Segmentation s = segmenter.segment(
      mesh, grid_with({rect(0.02, 0.02, 0.12, 0.12), rect(0.25, 0.25, 0.35, 0.35)}, 0.4),
      background);
  ASSERT_EQ(s.objects.size(), 1u) << describe(s);
  EXPECT_NEAR(s.objects[0].region.centroid_m.x(), 0.07, 0.01);
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    if (mesh.info[t].centroid_m.x() > 0.21f) {
      EXPECT_EQ(s.likely_changed[t], 0) << t;
    }
  }
  // With the clearance at the background's truncation (3 voxels), carved free space (signed
  // distance = truncation) still counts; above it nothing would.
  SegmentationConfig at_truncation;
  at_truncation.min_background_clearance_voxels = 3.0;
  EXPECT_EQ(ObjectSegmenter(at_truncation)
                .segment(mesh, grid_with({rect(0.02, 0.02, 0.12, 0.12)}, 0.4), background)
                .objects.size(),
            1u);
  SegmentationConfig beyond;
  beyond.min_background_clearance_voxels = 3.5;
  EXPECT_TRUE(ObjectSegmenter(beyond)
                  .segment(mesh, grid_with({rect(0.02, 0.02, 0.12, 0.12)}, 0.4), background)
                  .objects.empty());
}

// The real pipeline on the test room: the box added on the table is found once, where it is.
TEST(ObjectSegmenter, FindsTheAddedBoxInTheMappedRoom) {
  const sim::Scene background_scene = testing::room(false, true);
  const sim::Scene changed = testing::room(true, true);
  const auto background = testing::background_of(background_scene);
  mapping::TsdfMap map(testing::grid_config());
  map.carve_free(mapping::FreeRegion::cube(testing::kSurveyEye, 0.4));
  ChangeGridConfig gc;
  gc.voxel_size_m = 0.04;
  gc.bounds_m = testing::grid_config().bounds_m;
  ChangeGrid grid(gc);
  ChangeDetector detector(background, {});
  std::uint64_t seed = 1;
  for (const Isometry3& T : testing::survey_poses(testing::room_eyes(), -M_PI, M_PI, 12)) {
    const DepthFrame f = testing::render(changed, T, /*noise=*/true, seed++);
    map.integrate(f);
    grid.integrate(f, detector.detect(f));
  }
  const mapping::LabeledMesh mesh = mapping::mesh_whole_map(map.snapshot());
  ObjectSegmenter segmenter({});
  const Segmentation s = segmenter.segment(mesh, grid.snapshot(), background->map());
  ASSERT_EQ(s.objects.size(), 1u) << describe(s);
  const MeshRegion& r = s.objects[0].region;
  EXPECT_LT((r.centroid_m - (testing::kAddedBoxCenter + Vec3(0, 0, 0.02))).norm(), 0.05)
      << r.centroid_m.transpose();
  // Its bounds lie around the box (a voxel of slack), not over the table.
  EXPECT_TRUE((r.bounds_m.min_m.array() >
               (testing::kAddedBoxCenter - 0.5 * testing::kAddedBoxSize).array() - 0.06)
                  .all());
  EXPECT_TRUE((r.bounds_m.max_m.array() <
               (testing::kAddedBoxCenter + 0.5 * testing::kAddedBoxSize).array() + 0.06)
                  .all());
  // The floor box was not removed and nothing else changed.
  const mapping::MapSnapshot current = map.snapshot();
  const auto removed = segmenter.removed_regions(*background, grid.snapshot(), current);
  EXPECT_TRUE(removed.empty()) << describe(removed);
}

TEST(ObjectSegmenter, ARemovedBoxIsARemovedRegionNotAnObject) {
  const sim::Scene background_scene = testing::room(false, true);
  const sim::Scene changed = testing::room(false, false);
  const auto background = testing::background_of(background_scene);
  mapping::TsdfMap map(testing::grid_config());
  ChangeGridConfig gc;
  gc.voxel_size_m = 0.04;
  gc.bounds_m = testing::grid_config().bounds_m;
  ChangeGrid grid(gc);
  ChangeDetector detector(background, {});
  for (const Isometry3& T : testing::survey_poses(testing::room_eyes(), -M_PI, M_PI, 12)) {
    const DepthFrame f = testing::render(changed, T);
    map.integrate(f);
    grid.integrate(f, detector.detect(f));
  }
  ObjectSegmenter segmenter({});
  const Segmentation s = segmenter.segment(mapping::mesh_whole_map(map.snapshot()), grid.snapshot(),
                                           background->map());
  EXPECT_TRUE(s.objects.empty()) << describe(s);
  const std::vector<MeshRegion> removed =
      segmenter.removed_regions(*background, grid.snapshot(), map.snapshot());
  ASSERT_EQ(removed.size(), 1u) << describe(removed);
  // On the box's surface (its bounds and a voxel), with a good part of its 0.28 m^2.
  const Vec3 half = 0.5 * testing::kRemovedBoxSize + Vec3::Constant(0.04);
  EXPECT_TRUE(
      ((removed[0].centroid_m - testing::kRemovedBoxCenter).cwiseAbs().array() < half.array())
          .all())
      << removed[0].centroid_m.transpose();
  EXPECT_GT(removed[0].area_m2, 0.02);
}

// A region's width across its length: a strip's width, a patch's smaller side.
TEST(ObjectSegmenter, RegionWidthIsTheSecondPrincipalWidth) {
  const mapping::LabeledMesh mesh = flat_mesh(40, 0.01);  // 1 cm cells
  auto region_over = [&](const Aabb& box) {
    std::vector<std::uint8_t> selected(mesh.size(), 0);
    for (std::size_t t = 0; t < mesh.size(); ++t)
      selected[t] = box.contains(mesh.info[t].centroid_m.cast<double>());
    const std::vector<MeshRegion> regions = connected_regions(mesh, selected, 0.0);
    EXPECT_EQ(regions.size(), 1u);
    return regions.front();
  };
  // 1 cm x 30 cm, 2 cm x 30 cm, 10 cm x 20 cm.
  EXPECT_NEAR(region_width_m(mesh, region_over(rect(0.05, 0.05, 0.06, 0.35))), 0.01, 0.001);
  EXPECT_NEAR(region_width_m(mesh, region_over(rect(0.05, 0.05, 0.07, 0.35))), 0.02, 0.001);
  EXPECT_NEAR(region_width_m(mesh, region_over(rect(0.05, 0.05, 0.15, 0.25))), 0.10, 0.002);
  // A diagonal strip is as narrow as an axis-aligned one, whatever its bounding box.
  std::vector<std::uint8_t> diagonal(mesh.size(), 0);
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const auto& c = mesh.info[t].centroid_m;
    diagonal[t] = std::abs(c.x() - c.y()) < 0.01f;
  }
  const std::vector<MeshRegion> strip = connected_regions(mesh, diagonal, 0.0);
  ASSERT_EQ(strip.size(), 1u);
  EXPECT_LT(region_width_m(mesh, strip[0]), 0.03);
  EXPECT_GT(strip[0].bounds_m.max_m.x() - strip[0].bounds_m.min_m.x(), 0.3);
}

TEST(SegmentationConfig, RejectsOutOfRangeValues) {
  SegmentationConfig c;
  c.likely_changed_probability = 1.0;
  EXPECT_THROW(ObjectSegmenter{c}, std::invalid_argument);
  c = {};
  c.min_object_area_m2 = -1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.min_background_clearance_voxels = 4.5;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.min_removed_width_voxels = -0.5;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::object_modeling
