#include "vantage/mapping/completeness.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace vantage::mapping
