#include "vantage/view_selection/snapshot_queries.hpp"

#include <gtest/gtest.h>

#include "../mapping/synthetic_frames.hpp"
#include "analytic_map.hpp"
#include "small_world.hpp"
#include "vantage/mapping/tsdf_map.hpp"

namespace vantage::view_selection {
namespace {

bool inside_any(const std::vector<Aabb>& boxes, const Vec3& p) {
  for (const Aabb& b : boxes) {
    if (b.contains(p)) return true;
  }
  return false;
}

TEST(SnapshotQueriesTest, ChangedRegionsCoverEveryVoxelThatChanged) {
  const testing::SmallWorld& w = testing::small_world();
  ASSERT_GE(w.snapshots.size(), 2u);
  const SnapshotQueries older(w.snapshots[0]);
  const auto kept = older.retain();
  ASSERT_NE(kept, nullptr);
  const SnapshotQueries newer(w.snapshots[1]);
  std::vector<Aabb> regions;
  ASSERT_TRUE(newer.changed_regions_since(*kept, regions));
  EXPECT_FALSE(regions.empty());
  const mapping::MapSnapshot& a = *w.snapshots[0];
  const mapping::MapSnapshot& b = *w.snapshots[1];
  const double vs = a.voxel_size_m();
  std::size_t changed = 0, unchanged_outside = 0;
  const Aabb bounds = newer.bounds_m();
  for (double z = bounds.min_m.z() + 0.5 * vs; z < bounds.max_m.z(); z += vs) {
    for (double y = bounds.min_m.y() + 0.5 * vs; y < bounds.max_m.y(); y += vs) {
      for (double x = bounds.min_m.x() + 0.5 * vs; x < bounds.max_m.x(); x += vs) {
        const Vec3 p(x, y, z);
        const mapping::TsdfVoxel* va = a.voxel(a.voxel_index(p));
        const mapping::TsdfVoxel* vb = b.voxel(b.voxel_index(p));
        const bool differs = (va == nullptr) != (vb == nullptr) ||
                             (va && (va->sdf_m != vb->sdf_m || va->weight != vb->weight));
        if (differs) {
          ++changed;
          EXPECT_TRUE(inside_any(regions, p)) << p.transpose();
        } else if (!inside_any(regions, p)) {
          ++unchanged_outside;
        }
      }
    }
  }
  EXPECT_GT(changed, 0u);
  EXPECT_GT(unchanged_outside, 0u);  // the regions are not simply everything
  // Nothing changed between a snapshot and itself.
  regions.clear();
  ASSERT_TRUE(newer.changed_regions_since(*newer.retain(), regions));
  EXPECT_TRUE(regions.empty());
}

// The region known empty (the robot's body at a restart) frees the unseen voxels it holds, and
// the changed regions between queries with different regions are unknown (a free-space grid
// cached under one must be rebuilt under the other).
TEST(SnapshotQueriesTest, ARegionKnownEmptyFreesWhatItHoldsAndIsPartOfTheGrid) {
  const testing::SmallWorld& w = testing::small_world();
  const auto snapshot = w.snapshots.back();
  // An unseen voxel's centre (the grid's corner cell is outside every view).
  const double vs = snapshot->voxel_size_m();
  const Vec3 corner = snapshot->config().bounds_m.min_m + Vec3::Constant(1.5 * vs);
  ASSERT_EQ(snapshot->state_at(corner), mapping::VoxelState::kUnseen);
  const SnapshotQueries plain(snapshot);
  auto body = std::make_shared<mapping::FreeRegion>();
  body->spheres.push_back({corner, 2.0 * vs});
  const SnapshotQueries with_body(snapshot, body);
  EXPECT_FALSE(plain.is_ball_free(corner, 0.5 * vs));
  EXPECT_TRUE(with_body.is_ball_free(corner, 0.5 * vs));
  EXPECT_TRUE(with_body.retain()->is_ball_free(corner, 0.5 * vs));
  std::vector<Aabb> regions;
  EXPECT_FALSE(with_body.changed_regions_since(plain, regions));
  EXPECT_FALSE(plain.changed_regions_since(with_body, regions));
  EXPECT_TRUE(with_body.changed_regions_since(*with_body.retain(), regions));
  EXPECT_TRUE(regions.empty());
  // An empty region is no region.
  EXPECT_TRUE(SnapshotQueries(snapshot, std::make_shared<mapping::FreeRegion>())
                  .changed_regions_since(plain, regions));
}

// A 4 cm leg seen once from +x and once from +y. At the vertical edge between the two measured
// faces, a target's normal is diagonal and the voxel in front of it lies off both faces, where no
// ray ends: it counts as measured through its face neighbours (as the mesher labels it). The -x
// face, carved in front by rays passing beside it but never hit, is unmeasured.
TEST(SnapshotQueriesTest, EdgeOfTwoMeasuredFacesIsMeasuredButAnUnhitFaceIsNot) {
  namespace mt = mapping::testing;
  mapping::TsdfMap map(mt::thin_object_config(mt::kLegSceneBounds, true));
  ASSERT_TRUE(mt::integrate_leg_seen_from_two_sides(map));
  const SnapshotQueries q(std::make_shared<const mapping::MapSnapshot>(map.snapshot()));
  const Vec3 diagonal = Vec3(1, 1, 0).normalized();
  for (double z : {0.25, 0.35, 0.45}) {
    EXPECT_FALSE(q.is_unmeasured_surface(Vec3(0.02, 0.02, z), diagonal)) << z;
    EXPECT_FALSE(q.is_unmeasured_surface(Vec3(0.02, 0.0, z), Vec3::UnitX())) << z;
    EXPECT_TRUE(q.is_unmeasured_surface(Vec3(-0.02, 0.0, z), -Vec3::UnitX())) << z;
  }
}

TEST(SnapshotQueriesTest, AnotherKindOfMapOrGridCannotBeCompared) {
  const testing::SmallWorld& w = testing::small_world();
  const SnapshotQueries map(w.snapshots[0]);
  std::vector<Aabb> regions;
  EXPECT_FALSE(map.changed_regions_since(testing::AnalyticMap{}, regions));
  const SnapshotQueries other(std::make_shared<const mapping::MapSnapshot>());  // default grid
  EXPECT_FALSE(map.changed_regions_since(other, regions));
  EXPECT_EQ(testing::AnalyticMap{}.retain(), nullptr);
  EXPECT_EQ(map.bounds_m().min_m, w.scene.bounds.min_m);
  EXPECT_EQ(map.bounds_m().max_m, w.scene.bounds.max_m);
}

}  // namespace
}  // namespace vantage::view_selection
