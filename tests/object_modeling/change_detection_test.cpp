#include "vantage/object_modeling/change_detection.hpp"

#include <gtest/gtest.h>

#include "change_scenes.hpp"

namespace vantage::object_modeling {
namespace {

using testing::background_of;
using testing::floor_view;
using testing::room;
using testing::table_view;

// The detector's frames: 320 x 240, so that the test boxes have an inside away from their
// silhouettes (see ChangeDetectorTest::inside).
DepthFrame render(const sim::Scene& scene, const Isometry3& T_W_C, bool noise = false,
                  std::uint64_t seed = 1) {
  return testing::render(scene, T_W_C, noise, seed, CameraIntrinsics{}.scaled(0.5));
}

TEST(ChangePosterior, FollowsTheResidualInUnitsOfSigma) {
  const double s = 0.005;
  EXPECT_LT(change_posterior(0.0, s, 1.0, 1.0, 0.1, 0.1).p_added, 0.01);
  EXPECT_LT(change_posterior(0.0, s, 1.0, 1.0, 0.1, 0.1).p_removed, 0.01);
  EXPECT_LT(change_posterior(2 * s, s, 1.0, 1.0, 0.1, 0.1).p_added, 0.05);
  EXPECT_GT(change_posterior(6 * s, s, 1.0, 1.0, 0.1, 0.1).p_added, 0.99);
  EXPECT_GT(change_posterior(-6 * s, s, 1.0, 1.0, 0.1, 0.1).p_removed, 0.99);
  EXPECT_EQ(change_posterior(-6 * s, s, 1.0, 1.0, 0.1, 0.1).p_added, 0.0);
  // The same residual says less where the noise is larger.
  EXPECT_LT(change_posterior(0.02, 0.006, 1.0, 1.0, 0.1, 0.1).p_added,
            change_posterior(0.02, 0.004, 1.0, 1.0, 0.1, 0.1).p_added);
  // Monotone in the residual.
  double last = 0.0;
  for (double d = 0.0; d < 0.05; d += 0.002) {
    const double p = change_posterior(d, s, 1.0, 1.0, 0.1, 0.1).p_added;
    EXPECT_GE(p, last);
    last = p;
  }
}

class ChangeDetectorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    background_ = background_of(room(/*with_added=*/false, /*with_removed_box=*/true));
  }
  static void TearDownTestSuite() { background_.reset(); }
  static ChangeDetectionConfig config() {
    ChangeDetectionConfig c;
    c.pixel_stride = 1;
    return c;
  }
  // Of the pixels that show scene object `object` (by `object_ids`) where the true background
  // surface (`truth`, the background scene rendered from the same pose) lies more than 5 cm
  // from the measured one along the ray, the fraction with p > 0.5 in the given channel; and
  // the same fraction over every other evidence pixel. Closer than that (the foot of a box on a
  // table), a change hides in the background map's own uncertainty (s of 1-2 cm at 4 cm voxels).
  // Pixels near the object's silhouette are left out too (see inside()).
  struct Fractions {
    double on_object = 0.0;
    double elsewhere = 0.0;
    std::size_t object_pixels = 0;
  };
  // Whether the pixels within 10 of (u, v) all show `object`: away from its silhouette by more
  // than the detector's silhouette window (a voxel, 4 cm, about 8 px at 1.3 m in this camera).
  static bool inside(const std::vector<std::int32_t>& ids, const CameraIntrinsics& K, int u, int v,
                     std::int32_t object) {
    for (int dv = -10; dv <= 10; ++dv)
      for (int du = -10; du <= 10; ++du) {
        const int x = u + du, y = v + dv;
        if (x < 0 || y < 0 || x >= K.width_px || y >= K.height_px) return false;
        if (ids[static_cast<std::size_t>(y) * K.width_px + x] != object) return false;
      }
    return true;
  }
  static Fractions fractions(const ChangeImage& img, const DepthFrame& f, const DepthFrame& truth,
                             const std::vector<std::int32_t>& object_ids, std::int32_t object,
                             bool added) {
    std::size_t on = 0, on_hit = 0, off = 0, off_hit = 0;
    for (int j = 0; j < img.height; ++j)
      for (int i = 0; i < img.width; ++i) {
        const std::size_t k = img.index(i, j);
        if (img.kind[k] != PixelChange::kEvidence) continue;
        const bool hit = (added ? img.p_added[k] : img.p_removed[k]) > 0.5f;
        const std::size_t full = static_cast<std::size_t>(j * img.stride) * f.intrinsics.width_px +
                                 static_cast<std::size_t>(i * img.stride);
        if (object_ids[full] == object) {
          if (std::abs(truth.depth_m[full] - f.depth_m[full]) < 0.05) continue;
          if (!inside(object_ids, f.intrinsics, i * img.stride, j * img.stride, object)) continue;
          ++on;
          on_hit += hit;
        } else {
          ++off;
          off_hit += hit;
        }
      }
    return {on ? double(on_hit) / on : 0.0, off ? double(off_hit) / off : 0.0, on};
  }
  static std::shared_ptr<const BackgroundModel> background_;
};
std::shared_ptr<const BackgroundModel> ChangeDetectorTest::background_;

TEST_F(ChangeDetectorTest, TheUnchangedSceneUnderSensorNoiseGivesNoChange) {
  ChangeDetector detector(background_, config());
  for (const Isometry3& T : {table_view(), floor_view()}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const DepthFrame f = render(room(false, true), T, /*noise=*/true, seed);
      const ChangeImage& img = detector.detect(f);
      ASSERT_GT(img.evidence_pixels, img.kind.size() / 2);
      EXPECT_LT(double(img.added_pixels) / img.evidence_pixels, 0.01);
      EXPECT_LT(double(img.removed_pixels) / img.evidence_pixels, 0.01);
    }
  }
}

TEST_F(ChangeDetectorTest, AnAddedBoxIsInFrontOfTheBackground) {
  const sim::Scene changed = room(/*with_added=*/true, /*with_removed_box=*/true);
  const std::int32_t box = changed.find("added_box");
  ChangeDetector detector(background_, config());
  const DepthFrame f = render(changed, table_view(), /*noise=*/true);
  const DepthFrame truth = render(room(false, true), table_view());
  const ChangeImage& img = detector.detect(f);
  const Fractions added = fractions(img, f, truth, f.object_id, box, /*added=*/true);
  ASSERT_GT(added.object_pixels, 50u);
  EXPECT_GT(added.on_object, 0.97);
  EXPECT_LT(added.elsewhere, 0.01);
  // Nothing reads as removed: the box hides the table, it does not remove it.
  EXPECT_LT(double(img.removed_pixels) / img.evidence_pixels, 0.01);
}

TEST_F(ChangeDetectorTest, ARemovedBoxLeavesTheBackgroundSurfaceBehindTheRay) {
  const sim::Scene background_scene = room(false, true);
  const sim::Scene changed = room(false, /*with_removed_box=*/false);
  ChangeDetector detector(background_, config());
  const DepthFrame before = render(background_scene, floor_view());
  const DepthFrame after = render(changed, floor_view(), /*noise=*/true);
  const ChangeImage& img = detector.detect(after);
  // The pixels where the background showed the box now see the floor or wall behind it.
  const Fractions removed =
      fractions(img, after, before, before.object_id, background_scene.find("floor_box"), false);
  ASSERT_GT(removed.object_pixels, 50u);
  EXPECT_GT(removed.on_object, 0.97);
  EXPECT_LT(removed.elsewhere, 0.01);
  EXPECT_LT(double(img.added_pixels) / img.evidence_pixels, 0.01);
}

TEST_F(ChangeDetectorTest, WhereTheBackgroundSawNothingThereIsNoEvidence) {
  // A background mapped looking toward +y only (yaw in [0.3, 2.8]); a view toward -y.
  const sim::Scene scene = room(true, false);
  ChangeDetector detector(background_of(room(false, false), {testing::kSurveyEye}, 0.3, 2.8, 8),
                          config());
  const Isometry3 T = testing::look_at(Vec3(0.0, 0.0, 1.2), Vec3(0.0, -1.0, 0.6));
  const DepthFrame f = render(scene, T);
  const ChangeImage& img = detector.detect(f);
  std::size_t valid = 0, unknown = 0;
  for (std::size_t k = 0; k < img.kind.size(); ++k) {
    valid += img.kind[k] != PixelChange::kNoReading;
    unknown += img.kind[k] == PixelChange::kUnknown;
  }
  ASSERT_GT(valid, img.kind.size() / 2);
  EXPECT_GT(double(unknown) / valid, 0.9);
  EXPECT_EQ(img.added_pixels, 0u);
  EXPECT_EQ(img.removed_pixels, 0u);
}

TEST_F(ChangeDetectorTest, StrideEvaluatesEveryNthPixel) {
  ChangeDetectionConfig c = config();
  c.pixel_stride = 2;
  ChangeDetector detector(background_, c);
  const sim::Scene changed = room(true, true);
  const DepthFrame f = render(changed, table_view());
  const ChangeImage& img = detector.detect(f);
  EXPECT_EQ(img.width, 160);
  EXPECT_EQ(img.height, 120);
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i)
      EXPECT_EQ(img.measured_z_m[img.index(i, j)], f.depth_at(2 * i, 2 * j));
  const Fractions added = fractions(img, f, render(room(false, true), table_view()), f.object_id,
                                    changed.find("added_box"), true);
  EXPECT_GT(added.on_object, 0.97);
}

TEST(ChangeDetectionConfig, RejectsOutOfRangeValues) {
  ChangeDetectionConfig c;
  EXPECT_NO_THROW(c.validate());
  c.prior_added = 0.6;
  c.prior_removed = 0.5;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.pixel_stride = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.noise.sigma_base_m = -1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::object_modeling
