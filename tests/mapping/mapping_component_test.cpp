#include "vantage/mapping/mapping_component.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "synthetic_frames.hpp"
#include "vantage/runtime/context.hpp"
#include "vantage/runtime/graph.hpp"

namespace vantage::mapping {
namespace {

struct Sink final : runtime::Component {
  bool step(runtime::Context&) override { return false; }
  runtime::InputPort<MapSnapshotPtr>& map = add_latest_input<MapSnapshotPtr>("map");
};
struct Source final : runtime::Component {
  bool step(runtime::Context&) override { return false; }
  runtime::OutputPort<DepthFramePtr>& out = add_output<DepthFramePtr>("out");
};

TEST(MappingComponent, IntegratesQueuedFramesAndPublishesSnapshots) {
  MappingComponentConfig config;
  config.map.voxel_size_m = 0.05;
  config.map.bounds_m = {Vec3(-1.0, -2.0, -2.0), Vec3(3.0, 2.0, 2.0)};
  config.initial_free = FreeRegion::cube(Vec3::Zero(), 0.4);
  runtime::GraphBuilder graph;
  auto& source = graph.add<Source>("camera", runtime::ScheduleConfig{});
  auto& mapping = graph.add<MappingComponent>("mapping", runtime::ScheduleConfig{}, config);
  auto& sink = graph.add<Sink>("viewer", runtime::ScheduleConfig{});
  graph.connect("camera.out", "mapping.frames",
                {.capacity = 2, .policy = runtime::OverflowPolicy::kDropOldest});
  graph.connect("mapping.snapshot", "viewer.map");
  auto built = graph.build();
  const std::string name = "mapping";
  runtime::Context ctx = runtime::ContextAccess::make(name, 0.0);

  // First step without a frame publishes the carved map.
  EXPECT_TRUE(mapping.step(ctx));
  MapSnapshotPtr s;
  ASSERT_TRUE(sink.map.try_pop(s));
  EXPECT_EQ(s->integration_count(), 0u);
  EXPECT_EQ(s->state_at(Vec3(0.1, 0.0, 0.0)), VoxelState::kFree);
  EXPECT_FALSE(mapping.step(ctx));

  auto frame = std::make_shared<DepthFrame>(testing::render(
      testing::small_camera(40, 30, 50.0), testing::pose_looking(Vec3::Zero(), Vec3::UnitX()),
      [](const Vec3& o, const Vec3& d) { return testing::hit_plane(o, d, 0, 2.013); }));
  auto bad = std::make_shared<DepthFrame>(*frame);
  bad->T_W_C.translation().y() = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(source.out.try_push(frame));  // one is dropped
  EXPECT_EQ(mapping.frames.dropped(), 1u);
  while (mapping.step(ctx)) {
  }
  ASSERT_TRUE(sink.map.try_pop(s));
  EXPECT_EQ(s->integration_count(), 2u);
  EXPECT_EQ(s->state_at(Vec3(1.0, 0.0, 0.0)), VoxelState::kFree);

  ASSERT_TRUE(source.out.try_push(bad));
  EXPECT_TRUE(mapping.step(ctx));
  EXPECT_EQ(mapping.stats().frames_rejected, 1u);
  EXPECT_NE(mapping.last_error().find("T_W_C"), std::string_view::npos);
  EXPECT_FALSE(sink.map.try_pop(s));  // nothing new published
  EXPECT_EQ(mapping.stats().frames_integrated, 2u);
  // The owner's snapshot after the run holds every integrated frame, published or not.
  const MapSnapshotPtr last = mapping.make_snapshot();
  EXPECT_EQ(last->integration_count(), 2u);
  EXPECT_EQ(last->state_at(Vec3(1.0, 0.0, 0.0)), VoxelState::kFree);
}

}  // namespace
}  // namespace vantage::mapping
