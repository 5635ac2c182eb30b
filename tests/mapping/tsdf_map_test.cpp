#include "vantage/mapping/tsdf_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "synthetic_frames.hpp"

namespace vantage::mapping {
namespace {

using testing::render;
using testing::small_camera;

constexpr double kWallX = 2.013;

MapConfig wall_config() {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -2.0, -2.0), Vec3(3.0, 2.0, 2.0)};
  c.threads = 2;
  return c;
}

testing::Scene wall() {
  return [](const Vec3& o, const Vec3& d) { return testing::hit_plane(o, d, 0, kWallX); };
}

DepthFrame wall_frame(bool color = false) {
  return render(small_camera(80, 60, 60.0), testing::pose_looking(Vec3::Zero(), Vec3::UnitX()),
                wall(), color);
}

TEST(TsdfMap, WallSurfaceWithinHalfVoxelAndStatesAlongTheRay) {
  TsdfMap map(wall_config());
  const IntegrationResult r = map.integrate(wall_frame(true));
  ASSERT_TRUE(r.ok()) << to_string(r.status);
  EXPECT_GT(r.updated_blocks, 0u);
  const MapSnapshot snap = map.snapshot();
  const double vs = snap.voxel_size_m();
  // Along the optical axis: free in front, near surface at the wall, unseen behind the band.
  EXPECT_EQ(snap.state_at(Vec3(1.0, 0.01, 0.01)), VoxelState::kFree);
  EXPECT_EQ(snap.state_at(Vec3(kWallX, 0.01, 0.01)), VoxelState::kNearSurface);
  EXPECT_EQ(snap.state_at(Vec3(kWallX + 0.5, 0.01, 0.01)), VoxelState::kUnseen);
  // Outside the field of view: unseen.
  EXPECT_EQ(snap.state_at(Vec3(1.0, 1.5, 0.0)), VoxelState::kUnseen);
  // The zero crossing of the signed distance is within half a voxel of the wall.
  for (double y : {-0.5, 0.0, 0.3})
    for (double z : {-0.4, 0.0, 0.2}) {
      double lo = kWallX - 2 * vs, hi = kWallX + 2 * vs;
      auto sdf = [&](double x) { return snap.sdf_at(Vec3(x, y, z)); };
      ASSERT_TRUE(sdf(lo).has_value() && sdf(hi).has_value());
      ASSERT_GT(*sdf(lo), 0.0f);
      ASSERT_LT(*sdf(hi), 0.0f);
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        (*sdf(mid) > 0.0f ? lo : hi) = mid;
      }
      EXPECT_NEAR(lo, kWallX, 0.5 * vs) << "y " << y << " z " << z;
    }
  // Color of the band voxels comes from the frame.
  const TsdfVoxel* v = snap.voxel(snap.voxel_index(Vec3(kWallX, 0.01, 0.01)));
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->color[0], 200);
  EXPECT_EQ(v->color[2], 40);
}

// The limits of an object model's integration: free-only readings carve and add no surface;
// only the listed blocks change.
TEST(TsdfMap, FreeOnlyReadingsCarveWithoutSurfaceAndBlocksLimitTheUpdate) {
  const DepthFrame frame = wall_frame();
  const std::vector<std::uint8_t> free_only(frame.depth_m.size(), 1);
  TsdfMap carved(wall_config());
  ASSERT_TRUE(carved.integrate(frame, {.free_only = free_only}).ok());
  const MapSnapshot c = carved.snapshot();
  EXPECT_EQ(c.state_at(Vec3(1.0, 0.01, 0.01)), VoxelState::kFree);
  EXPECT_EQ(c.state_at(Vec3(kWallX, 0.01, 0.01)), VoxelState::kUnseen);  // no band
  // Only the blocks listed: one block on the optical axis, halfway to the wall.
  TsdfMap limited(wall_config());
  const BlockIndex b = block_of_voxel(c.voxel_index(Vec3(1.0, 0.01, 0.01)));
  const std::vector<BlockIndex> blocks = {b};
  const IntegrationResult r = limited.integrate(frame, {.blocks = blocks});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.candidate_blocks, 1u);
  EXPECT_EQ(limited.block_count(), 1u);
  EXPECT_EQ(limited.snapshot().state_at(Vec3(1.0, 0.01, 0.01)), VoxelState::kFree);
  // A mask of another size is no frame.
  const std::vector<std::uint8_t> short_mask(frame.depth_m.size() - 1, 0);
  EXPECT_EQ(limited.integrate(frame, {.free_only = short_mask}).status,
            IntegrationStatus::kInvalidDepthImage);
}

TEST(TsdfMap, RayCastStopsAtSurfaceOrUnseen) {
  TsdfMap map(wall_config());
  ASSERT_TRUE(map.integrate(wall_frame()).ok());
  const MapSnapshot snap = map.snapshot();
  const RayCastResult hit = snap.cast_ray(Vec3(0.3, 0, 0), Vec3(1, 0.05, 0.02), 10.0);
  EXPECT_EQ(hit.hit, RayHit::kSurface);
  EXPECT_NEAR(hit.point_m.x(), kWallX, snap.voxel_size_m());
  const RayCastResult unseen = snap.cast_ray(Vec3(0.3, 0, 0), Vec3(0, 1, 0), 10.0);
  EXPECT_EQ(unseen.hit, RayHit::kUnseen);
  EXPECT_GT(unseen.distance_m, 0.1);  // the frustum's side at 30 degrees: 0.17 m
  EXPECT_LT(unseen.distance_m, 0.3);
  const RayCastResult end = snap.cast_ray(Vec3(0.3, 0, 0), Vec3(1, 0, 0), 1.0);
  EXPECT_EQ(end.hit, RayHit::kReachedEnd);
}

TEST(TsdfMap, BallQueryUnseenCountsAsOccupiedExceptInTheCarve) {
  MapConfig c = wall_config();
  TsdfMap map(c);
  map.carve_free(FreeRegion::cube(Vec3(0.0, 0.0, 0.0), 0.4));
  ASSERT_TRUE(map.integrate(wall_frame()).ok());
  const MapSnapshot snap = map.snapshot();
  EXPECT_TRUE(snap.is_ball_free(Vec3(1.0, 0.0, 0.0), 0.2));
  EXPECT_FALSE(snap.is_ball_free(Vec3(kWallX - 0.1, 0.0, 0.0), 0.2));  // touches the wall
  EXPECT_FALSE(snap.is_ball_free(Vec3(1.0, 1.2, 0.0), 0.2));           // unseen
  // Behind the camera only the carve is known; a ball inside it is free.
  EXPECT_EQ(snap.state_at(Vec3(-0.1, 0.0, 0.0)), VoxelState::kFree);
  EXPECT_TRUE(snap.is_ball_free(Vec3(-0.05, 0.0, 0.0), 0.1));
  EXPECT_FALSE(snap.is_ball_free(Vec3(-0.3, 0.0, 0.0), 0.1));
  // A region the caller knows empty counts like the carve, for the voxels whose centres it holds
  // (a sphere of the ball's own radius misses the cells it only grazes), but never for what was
  // seen: the wall stays.
  FreeRegion body;
  body.spheres.push_back({Vec3(-0.3, 0.0, 0.0), 0.1});
  EXPECT_FALSE(snap.is_ball_free(Vec3(-0.3, 0.0, 0.0), 0.1, true, &body));
  body.spheres[0].radius_m = 0.1 + 0.5 * std::sqrt(3.0) * c.voxel_size_m;
  EXPECT_TRUE(snap.is_ball_free(Vec3(-0.3, 0.0, 0.0), 0.1, true, &body));
  EXPECT_FALSE(snap.is_ball_free(Vec3(-0.3, 0.0, 0.0), 0.1, false, &body));
  body.spheres.push_back({Vec3(kWallX, 0.0, 0.0), 0.5});
  EXPECT_FALSE(snap.is_ball_free(Vec3(kWallX - 0.1, 0.0, 0.0), 0.2, true, &body));
  // Outside the bounds is never free.
  EXPECT_FALSE(snap.is_ball_free(Vec3(-1.5, 0.0, 0.0), 0.1));
  body.spheres.push_back({Vec3(-1.5, 0.0, 0.0), 0.5});
  EXPECT_FALSE(snap.is_ball_free(Vec3(-1.5, 0.0, 0.0), 0.1, true, &body));
}

TEST(TsdfMap, InvalidDepthsCarryNoInformation) {
  const DepthFrame good = wall_frame();
  DepthFrame garbage = good;
  const float bad[] = {0.0f,
                       std::numeric_limits<float>::quiet_NaN(),
                       std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity(),
                       -1.0f,
                       0.05f,
                       10.0f};
  for (std::size_t i = 0; i < garbage.depth_m.size(); ++i) garbage.depth_m[i] = bad[i % 7];
  TsdfMap all_bad(wall_config());
  const IntegrationResult r = all_bad.integrate(garbage);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.valid_pixels, 0u);
  EXPECT_EQ(all_bad.block_count(), 0u);

  // Half the image garbage == half the image "no reading".
  DepthFrame half_garbage = good, half_zero = good;
  const int W = good.intrinsics.width_px;
  for (std::size_t i = 0; i < good.depth_m.size(); ++i)
    if (static_cast<int>(i % W) >= W / 2) {
      half_garbage.depth_m[i] = bad[i % 7];
      half_zero.depth_m[i] = 0.0f;
    }
  TsdfMap a(wall_config()), b(wall_config());
  ASSERT_TRUE(a.integrate(half_garbage).ok());
  ASSERT_TRUE(b.integrate(half_zero).ok());
  const MapSnapshot sa = a.snapshot(), sb = b.snapshot();
  ASSERT_EQ(sa.block_count(), sb.block_count());
  sa.layer().for_each([&](const TsdfLayer::Entry& e) {
    const TsdfBlock* other = sb.layer().block(e.index);
    ASSERT_NE(other, nullptr);
    for (int i = 0; i < kBlockVoxels; ++i) {
      ASSERT_EQ(e.block->voxels[i].weight, other->voxels[i].weight);
      ASSERT_EQ(e.block->voxels[i].sdf_m, other->voxels[i].sdf_m);
    }
  });
}

TEST(TsdfMap, InvalidPosesAreRejectedWithoutTouchingTheMap) {
  TsdfMap map(wall_config());
  DepthFrame f = wall_frame();
  f.T_W_C.translation().x() = std::numeric_limits<double>::quiet_NaN();
  IntegrationResult r = map.integrate(f);
  EXPECT_EQ(r.status, IntegrationStatus::kInvalidPose);
  EXPECT_NE(to_string(r.status).find("T_W_C"), std::string_view::npos);

  f = wall_frame();
  f.T_W_C.linear() = Quat(1.0, 0.5, 0.0, 0.0).toRotationMatrix();  // not normalized
  r = map.integrate(f);
  EXPECT_EQ(r.status, IntegrationStatus::kInvalidPose);

  f = wall_frame();
  f.depth_m.pop_back();
  EXPECT_EQ(map.integrate(f).status, IntegrationStatus::kInvalidDepthImage);
  EXPECT_EQ(map.block_count(), 0u);
  EXPECT_EQ(map.integration_count(), 0u);
}

TEST(TsdfMap, NothingOutsideThePaddedBoundsIsMapped) {
  MapConfig c = wall_config();
  c.bounds_m = {Vec3(-0.5, -0.5, -0.5), Vec3(1.0, 0.5, 0.5)};  // the wall is outside
  TsdfMap map(c);
  ASSERT_TRUE(map.integrate(wall_frame()).ok());
  const MapSnapshot snap = map.snapshot();
  snap.layer().for_each([&](const TsdfLayer::Entry& e) {
    EXPECT_GE(e.index.x, snap.min_block().x);
    EXPECT_LE(e.index.x, snap.max_block().x);
    EXPECT_GE(e.index.y, snap.min_block().y);
    EXPECT_LE(e.index.y, snap.max_block().y);
  });
  EXPECT_EQ(snap.voxel(snap.voxel_index(Vec3(kWallX, 0, 0))), nullptr);
  EXPECT_EQ(snap.state_at(Vec3(0.8, 0, 0)), VoxelState::kFree);
}

TEST(TsdfMap, CarveMarksFreeInsideBoundsAndDirtyBitsPerConsumer) {
  TsdfMap map(wall_config());
  map.carve_free(FreeRegion::cube(Vec3(0.5, 0.5, 0.5), 0.4));
  Sphere s;
  s.center_m = Vec3(-0.5, 0.0, 0.0);
  s.radius_m = 0.2;
  FreeRegion spheres;
  spheres.spheres.push_back(s);
  map.carve_free(spheres);
  const MapSnapshot snap = map.snapshot();
  EXPECT_EQ(snap.state_at(Vec3(0.5, 0.5, 0.5)), VoxelState::kFree);
  EXPECT_EQ(snap.state_at(Vec3(0.68, 0.5, 0.5)), VoxelState::kFree);
  EXPECT_EQ(snap.state_at(Vec3(0.8, 0.5, 0.5)), VoxelState::kUnseen);
  EXPECT_EQ(snap.state_at(Vec3(-0.5, 0.15, 0.0)), VoxelState::kFree);
  EXPECT_EQ(snap.state_at(Vec3(-0.5, 0.15, 0.15)), VoxelState::kUnseen);
  const std::size_t blocks = map.block_count();
  EXPECT_EQ(map.take_dirty(MapConsumer::kMesh).size(), blocks);
  EXPECT_TRUE(map.take_dirty(MapConsumer::kMesh).empty());
  EXPECT_EQ(map.take_dirty(MapConsumer::kChangeDetection).size(), blocks);
  ASSERT_TRUE(map.integrate(wall_frame()).ok());
  const auto dirty = map.take_dirty(MapConsumer::kMesh);
  EXPECT_GT(dirty.size(), 0u);
  EXPECT_LE(dirty.size(), map.block_count());
}

TEST(TsdfMap, RepeatedObservationsSaturateAndStopChangingFreeBlocks) {
  MapConfig c = wall_config();
  c.max_weight = 3;
  TsdfMap map(c);
  const DepthFrame f = wall_frame();
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(map.integrate(f).ok());
  const MapSnapshot snap = map.snapshot();
  const TsdfVoxel* v = snap.voxel(snap.voxel_index(Vec3(1.0, 0.0, 0.0)));
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->weight, 3.0f);
  const IntegrationResult again = map.integrate(f);
  // Only band voxels keep changing (their running mean is re-weighted); free blocks do not.
  EXPECT_LT(again.updated_blocks, snap.block_count());
}

TEST(TsdfMap, MemoryReport) {
  TsdfMap map(wall_config());
  ASSERT_TRUE(map.integrate(wall_frame()).ok());
  const MemoryReport m = map.snapshot().memory();
  EXPECT_EQ(m.voxels, m.blocks * 512);
  EXPECT_GE(m.bytes_per_voxel(), static_cast<double>(sizeof(TsdfVoxel)));
  EXPECT_LT(m.bytes_per_voxel(), 16.0);
  std::printf("memory: %zu blocks, %.2f bytes per voxel, %.3f MiB\n", m.blocks, m.bytes_per_voxel(),
              m.total_bytes() / 1048576.0);
}

}  // namespace
}  // namespace vantage::mapping
