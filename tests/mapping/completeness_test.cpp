#include "vantage/mapping/completeness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "synthetic_frames.hpp"
#include "vantage/mapping/tsdf_map.hpp"

namespace vantage::mapping {
namespace {

TEST(Completeness, ObservedAndKnownFreePredicates) {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -2.0, -2.0), Vec3(3.0, 2.0, 2.0)};
  TsdfMap map(c);
  // A 10 cm thick slab seen from the front (-x side).
  const Vec3 lo(1.513, -3.0, -3.0), hi(1.613, 3.0, 3.0);
  ASSERT_TRUE(map.integrate(testing::render(testing::small_camera(80, 60, 50.0),
                                            testing::pose_looking(Vec3::Zero(), Vec3::UnitX()),
                                            [&](const Vec3& o, const Vec3& d) {
                                              return testing::hit_box_outside(o, d, lo, hi);
                                            }))
                  .ok());
  const auto observed = make_observed_predicate(map.snapshot());
  const auto known_free = make_known_free_predicate(map.snapshot());
  EXPECT_TRUE(observed(Vec3(lo.x(), 0.1, 0.1), -Vec3::UnitX()));   // the front face
  EXPECT_FALSE(observed(Vec3(hi.x(), 0.1, 0.1), Vec3::UnitX()));   // its back face
  EXPECT_FALSE(observed(Vec3(lo.x(), 1.9, 0.1), -Vec3::UnitX()));  // outside the view
  EXPECT_TRUE(known_free(Vec3(1.0, 0.0, 0.0)));
  EXPECT_TRUE(known_free(Vec3(lo.x() - 0.04, 0.0, 0.0)));   // near the surface, free side
  EXPECT_FALSE(known_free(Vec3(lo.x() + 0.05, 0.0, 0.0)));  // inside the slab
  EXPECT_FALSE(known_free(Vec3(1.0, 1.5, 0.0)));            // unseen
}

// A 4 cm table top (two voxels at 2 cm, as in the shipped configs) seen obliquely from above,
// and the space under it carved by rays passing below it: the map holds a zero crossing at its
// underside, but no ray measured that surface, so it is not observed. Then one view from below
// measures it. The two voxels around the underside, 1 cm from it on either side, keep signed
// distances beyond 1.5 voxels (ten free updates and ten oblique band updates against one from
// below), but the crossing they make is where the underside is, so it is observed.
TEST(Completeness, ObservedNeedsAMeasuredCrossingNotANearZeroVoxel) {
  const Vec3 top_lo(-0.3, -0.3, 0.6), top_hi(0.3, 0.3, 0.64);
  TsdfMap map(testing::thin_object_config({Vec3(-1.5, -1.5, -0.1), Vec3(1.5, 1.5, 1.6)}, false));
  const auto scene = [&](const Vec3& o, const Vec3& d) {
    return std::min({testing::hit_box_outside(o, d, top_lo, top_hi),
                     testing::hit_plane(o, d, 2, 0.0), testing::hit_plane(o, d, 0, 1.4)});
  };
  const CameraIntrinsics K = testing::small_camera(80, 60, 60.0);
  // Ten views of the top from 35 degrees off vertical: along those rays the voxels inside the
  // top lie about 3.7 cm behind its upper face.
  const double tilt = 35.0 * M_PI / 180.0;
  const Vec3 toward_top(std::sin(tilt), 0.0, -std::cos(tilt));
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(map
                    .integrate(testing::render(
                        K, testing::pose_looking(Vec3(0, 0, 0.64) - toward_top, toward_top), scene))
                    .ok());
  // Two rows of nearly horizontal rays at z = 0.59, under the top, ending on the wall x = 1.4.
  const CameraIntrinsics K_flat = testing::small_camera(80, 2, 60.0);
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(map
                    .integrate(testing::render(
                        K_flat, testing::pose_looking(Vec3(-1.2, 0.0, 0.59), Vec3::UnitX()), scene))
                    .ok());
  const Vec3 top(0.01, 0.01, 0.64), underside(0.01, 0.01, 0.6);
  {
    const MapSnapshot snap = map.snapshot();
    const TsdfVoxel* below = snap.voxel(snap.voxel_index(Vec3(0.01, 0.01, 0.59)));
    const TsdfVoxel* inside = snap.voxel(snap.voxel_index(Vec3(0.01, 0.01, 0.61)));
    ASSERT_TRUE(below && inside && below->weight > 0.0f && inside->weight > 0.0f);
    ASSERT_GT(below->sdf_m, 0.0f);  // a crossing at the underside, inferred
    ASSERT_LT(inside->sdf_m, 0.0f);
    const auto observed = make_observed_predicate(snap);
    EXPECT_TRUE(observed(top, Vec3::UnitZ()));
    EXPECT_FALSE(observed(underside, -Vec3::UnitZ()));
    EXPECT_FALSE(observed(top, -Vec3::UnitZ()));  // the right place, the wrong side
  }
  ASSERT_TRUE(map.integrate(testing::render(
                                K, testing::pose_looking(Vec3(0, 0, 0.05), Vec3::UnitZ()), scene))
                  .ok());
  const MapSnapshot snap = map.snapshot();
  const TsdfVoxel* below = snap.voxel(snap.voxel_index(Vec3(0.01, 0.01, 0.59)));
  const TsdfVoxel* inside = snap.voxel(snap.voxel_index(Vec3(0.01, 0.01, 0.61)));
  EXPECT_GT(below->sdf_m, 1.5f * snap.voxel_size_m());
  EXPECT_LT(inside->sdf_m, -1.5f * snap.voxel_size_m());
  EXPECT_TRUE(make_observed_predicate(snap)(underside, -Vec3::UnitZ()));
}

}  // namespace
}  // namespace vantage::mapping
