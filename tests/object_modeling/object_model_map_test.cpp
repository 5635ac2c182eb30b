#include "vantage/object_modeling/object_model_map.hpp"

#include <gtest/gtest.h>

#include "change_scenes.hpp"
#include "vantage/common/ray_caster.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/object_modeling/change_grid.hpp"

namespace vantage::object_modeling {
namespace {

using testing::background_of;
using testing::look_at;
using testing::render;
using testing::room;

// Distance (m) from p to the surface of the added box (0 inside it).
double distance_to_added_box(const Eigen::Vector3f& p) {
  const Vec3 d =
      ((p.cast<double>() - testing::kAddedBoxCenter).cwiseAbs() - 0.5 * testing::kAddedBoxSize)
          .cwiseMax(0.0);
  return d.norm();
}

// The table and the added box from four places around it (noisy frames).
std::vector<Isometry3> table_views() {
  std::vector<Isometry3> v = {testing::table_view()};
  for (double a : {-0.4, 0.0, 0.4})
    v.push_back(
        look_at(Vec3(0.3 + 1.0 * std::sin(a), 0.3 - 1.0 * std::cos(a), 1.3), Vec3(0.3, 0.3, 0.75)));
  return v;
}

class ObjectModelMapTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { background_ = background_of(room(false, false)); }
  static void TearDownTestSuite() { background_.reset(); }
  static std::shared_ptr<const BackgroundModel> background_;
};
std::shared_ptr<const BackgroundModel> ObjectModelMapTest::background_;

// The object modeling component's steps, frame by frame: the added box's model is built from its
// own pixels and holds its surface, not the table's.
TEST_F(ObjectModelMapTest, AnAddedBoxsModelIsItsOwnSurface) {
  const sim::Scene scene = room(/*with_added=*/true, /*with_removed_box=*/false);
  const mapping::MapConfig map_config = testing::grid_config();
  mapping::TsdfMap map(map_config);
  map.carve_free(mapping::FreeRegion::cube(testing::kSurveyEye, 0.4));
  ChangeDetector detector(background_, ChangeDetectionConfig{});
  ChangeGridConfig grid_config;
  grid_config.voxel_size_m = map_config.voxel_size_m;
  grid_config.bounds_m = map_config.bounds_m;
  ChangeGrid grid(grid_config);
  ObjectSegmenter segmenter({});
  ObjectModelMap models(map_config, {});
  mapping::IncrementalMesher mesher(1);
  std::vector<ObjectModel> objects;
  std::size_t attributed = 0;
  std::uint64_t seed = 1;
  for (int round = 0; round < 2; ++round)
    for (const Isometry3& T : table_views()) {
      const DepthFrame f = render(scene, T, /*noise=*/true, seed++);
      ASSERT_TRUE(map.integrate(f).ok());
      const ChangeImage& image = detector.detect(f);
      grid.integrate(f, image);
      attributed += models.integrate(f, image);
      Segmentation s =
          segmenter.segment(mesher.update(map.snapshot()), grid.snapshot(), background_->map());
      models.update_models(s.objects);
      objects = std::move(s.objects);
    }
  ASSERT_EQ(objects.size(), 1u);
  const ObjectModel& box = objects[0];
  EXPECT_GT(attributed, 0u);
  ASSERT_GT(box.mesh.size(), 20u);
  // Every model triangle lies on the box, within a voxel and a half (the evaluation's tolerance).
  const double tolerance = 1.5 * map_config.voxel_size_m;
  double near_area = 0.0, area = 0.0;
  for (const mapping::TriangleInfo& t : box.mesh.info) {
    EXPECT_EQ(t.label, mapping::TriangleLabel::kSurface);
    area += t.area_m2;
    if (distance_to_added_box(t.centroid_m) <= tolerance) near_area += t.area_m2;
  }
  EXPECT_GE(near_area, 0.95 * area) << near_area << " of " << area << " m^2";
  // It holds the faces the views saw: the top, and the -y and -x sides.
  RayCaster caster;
  caster.set_mesh(box.mesh.vertices_m, box.mesh.triangles);
  const Vec3 h = 0.5 * testing::kAddedBoxSize, c = testing::kAddedBoxCenter;
  int held = 0, total = 0;
  for (double a : {-0.5, 0.0, 0.5})
    for (double b : {-0.5, 0.0, 0.5})
      for (const Vec3& p : {Vec3(c + Vec3(a * h.x(), b * h.y(), h.z())),
                            Vec3(c + Vec3(a * h.x(), -h.y(), 0.5 * (b + 1.0) * h.z())),
                            Vec3(c + Vec3(-h.x(), a * h.y(), 0.5 * (b + 1.0) * h.z()))}) {
        ++total;
        held += caster.any_within(p, tolerance);
      }
  EXPECT_GE(held, total * 9 / 10) << held << " of " << total;
  // Its map-mesh triangles are the segmentation's, apart from the model.
  EXPECT_EQ(box.map_mesh.size(), box.region.triangles.size());
}

// Pixels whose point lies among a known object's voxels are its, evidence or none; the others
// are nobody's.
TEST_F(ObjectModelMapTest, AKnownObjectsPixelsCountWithoutEvidence) {
  const sim::Scene scene = room(/*with_added=*/true, /*with_removed_box=*/false);
  const mapping::MapConfig map_config = testing::grid_config();
  ObjectModelMap models(map_config, {});
  const DepthFrame f = render(scene, testing::table_view());
  ChangeImage no_evidence;  // every evaluated pixel: the background did not look there
  no_evidence.stride = 2;
  no_evidence.width = f.intrinsics.width_px / 2;
  no_evidence.height = f.intrinsics.height_px / 2;
  no_evidence.kind.assign(static_cast<std::size_t>(no_evidence.width) * no_evidence.height,
                          PixelChange::kUnknown);
  no_evidence.p_added.assign(no_evidence.kind.size(), 0.0f);
  EXPECT_EQ(models.integrate(f, no_evidence), 0u);
  // An object known by its voxels: the box's top face.
  ObjectModel top;
  top.id = 1;
  const double vs = map_config.voxel_size_m;
  const Vec3 h = 0.5 * testing::kAddedBoxSize, c = testing::kAddedBoxCenter;
  for (double x = -h.x() + 0.5 * vs; x < h.x(); x += vs)
    for (double y = -h.y() + 0.5 * vs; y < h.y(); y += vs) {
      mapping::TriangleInfo t;
      t.centroid_m = (c + Vec3(x, y, h.z() + 0.25 * vs)).cast<float>();
      top.map_mesh.info.push_back(t);
    }
  std::vector<ObjectModel> objects = {top};
  models.update_models(objects);
  EXPECT_TRUE(objects[0].mesh.triangles.empty());
  const std::size_t attributed = models.integrate(f, no_evidence);
  // The top face's pixels and a voxel's margin round it, not the rest of the image.
  EXPECT_GT(attributed, 20u);
  EXPECT_LT(attributed, f.depth_m.size() / 10);
  models.update_models(objects);
  ASSERT_FALSE(objects[0].mesh.triangles.empty());
  // On the box, and no lower than its mask reaches (the top's voxels, and attribution_voxels
  // more).
  const double mask_bottom_z =
      (std::floor((c.z() + h.z() + 0.25 * vs) / vs) - ObjectModelConfig{}.attribution_voxels) * vs;
  for (const mapping::TriangleInfo& t : objects[0].mesh.info) {
    EXPECT_GE(t.centroid_m.z(), mask_bottom_z);
    EXPECT_LE(distance_to_added_box(t.centroid_m), 1.5 * vs);
  }
  // A frame that does not match its intrinsics is no frame.
  DepthFrame bad = f;
  bad.depth_m.pop_back();
  EXPECT_EQ(models.integrate(bad, no_evidence), 0u);
}

TEST(ObjectModelConfig, RejectsOutOfRangeValues) {
  for (int r : {-1, 9}) {
    ObjectModelConfig c;
    c.attribution_voxels = r;
    EXPECT_THROW(c.validate(), std::invalid_argument) << r;
    EXPECT_THROW(ObjectModelMap(testing::grid_config(), c), std::invalid_argument) << r;
  }
  EXPECT_NO_THROW(ObjectModelConfig{}.validate());
}

}  // namespace
}  // namespace vantage::object_modeling
