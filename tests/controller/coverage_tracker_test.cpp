#include "vantage/controller/coverage_tracker.hpp"

#include <gtest/gtest.h>

#include "room_walk.hpp"
#include "vantage/mapping/completeness.hpp"
#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::controller {
namespace {

// SIMENV1 at 5 cm, the camera on a path through the room: after every frame the tracker's
// figures equal GroundTruth's over every sample, while it evaluates fewer of them.
TEST(CoverageTrackerTest, EqualsTheFullEvaluationAfterEveryFrameAndEvaluatesLess) {
  testing::RoomWalk walk(VANTAGE_SOURCE_DIR);
  sim::GroundTruthParams gp;
  gp.samples_per_m2 = 2500;
  gp.voxel_size_m = 0.05;
  gp.min_range_m = walk.camera().min_range_m;
  gp.max_range_m = walk.camera().max_range_m;
  const auto truth = std::make_shared<const sim::GroundTruth>(walk.scene(), gp);
  CoverageTracker tracker(truth);
  std::size_t partial_surface = 0, partial_free = 0, frames = 0;
  for (int i = 0; i < 14; ++i) {
    const mapping::MapSnapshot snapshot = walk.step(i);
    tracker.update(snapshot);
    EXPECT_EQ(tracker.last_stats().full, i == 0);
    EXPECT_EQ(tracker.coverage(),
              truth->surface_coverage(mapping::make_observed_predicate(snapshot)))
        << "frame " << i;
    EXPECT_EQ(tracker.completeness(),
              truth->free_space_completeness(mapping::make_known_free_predicate(snapshot)))
        << "frame " << i;
    if (i > 0) {
      partial_surface += tracker.last_stats().surface_evaluated;
      partial_free += tracker.last_stats().free_evaluated;
      ++frames;
    }
  }
  EXPECT_GT(tracker.coverage(), 0.1);
  EXPECT_LT(partial_surface, frames * truth->observable_samples().size());
  EXPECT_LT(partial_free, frames * truth->free_voxel_count());
}

TEST(CoverageTrackerTest, StartsOverForAnotherMap) {
  const sim::Scene scene = sim::load_scene(VANTAGE_SOURCE_DIR "/config/scenes/simenv1.yaml");
  sim::GroundTruthParams gp;
  gp.samples_per_m2 = 400;
  gp.voxel_size_m = 0.1;
  const auto truth = std::make_shared<const sim::GroundTruth>(scene, gp);
  CoverageTracker tracker(truth);
  mapping::MapConfig mc;
  mc.voxel_size_m = 0.05;
  mc.bounds_m = scene.bounds;
  mapping::TsdfMap a(mc);
  const sim::DepthCamera sensor(scene, CameraIntrinsics{}.scaled(0.25));
  DepthFrame frame;
  sensor.render(optical_from_body(scene.start_pose), frame);
  a.integrate(frame);
  a.integrate(frame);
  tracker.update(a.snapshot());
  const double seen = tracker.coverage();
  EXPECT_GT(seen, 0.0);
  mapping::TsdfMap b(mc);  // an empty map, integration count 0: not a later state of a
  tracker.update(b.snapshot());
  EXPECT_TRUE(tracker.last_stats().full);
  EXPECT_EQ(tracker.coverage(), 0.0);
}

}  // namespace
}  // namespace vantage::controller
