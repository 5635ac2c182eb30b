#include "vantage/mapping/map_snapshot.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "synthetic_frames.hpp"
#include "vantage/mapping/tsdf_map.hpp"

namespace vantage::mapping {
namespace {

using testing::render;
using testing::small_camera;

MapConfig room_config() {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 1.8)};
#if defined(__SANITIZE_THREAD__)
  // TBB is not built with ThreadSanitizer, so hand-offs between its workers would read as races;
  // under TSan the map integrates on the mapping thread alone and TSan checks what this test is
  // about: readers holding snapshots while that thread integrates.
  c.threads = 1;
#else
  c.threads = 2;
#endif
  return c;
}

std::vector<DepthFrame> room_frames(int n) {
  const Vec3 lo(-0.95, -0.93, 0.02), hi(0.97, 0.91, 1.75);
  const auto scene = [&](const Vec3& o, const Vec3& d) {
    return testing::hit_box_inside(o, d, lo, hi);
  };
  std::vector<DepthFrame> frames;
  for (int i = 0; i < n; ++i) {
    const double a = 0.7 * i;
    frames.push_back(
        render(small_camera(64, 48, 60.0),
               testing::pose_looking(Vec3(0.1 * std::cos(a), 0.1 * std::sin(a), 0.9),
                                     Vec3(std::cos(a), std::sin(a), 0.2 * std::sin(2 * a))),
               scene));
  }
  return frames;
}

// Order-independent checksum of every voxel of a snapshot.
std::uint64_t checksum(const MapSnapshot& s) {
  std::uint64_t sum = 0;
  s.layer().for_each([&](const TsdfLayer::Entry& e) {
    std::uint64_t h = hash_index(e.index);
    for (const TsdfVoxel& v : e.block->voxels) {
      std::uint32_t a, b;
      std::memcpy(&a, &v.sdf_m, 4);
      std::memcpy(&b, &v.weight, 4);
      h = (h ^ a) * 0x100000001B3ull;
      h = (h ^ b) * 0x100000001B3ull;
    }
    sum += h;
  });
  return sum;
}

TEST(MapSnapshot, CopyOnWriteCopiesOnlyTouchedBlocks) {
  TsdfMap map(room_config());
  const auto frames = room_frames(2);
  ASSERT_TRUE(map.integrate(frames[0]).ok());
  const MapSnapshot first = map.snapshot();
  const std::uint64_t before = checksum(first);
  const IntegrationResult r = map.integrate(frames[1]);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.updated_blocks, r.copied_blocks + r.allocated_blocks);
  EXPECT_GT(r.copied_blocks, 0u);
  const MapSnapshot second = map.snapshot();
  EXPECT_EQ(checksum(first), before);  // the old snapshot did not change
  EXPECT_NE(checksum(second), before);
  EXPECT_EQ(second.changed_blocks_since(first).size(), r.updated_blocks);
  // Untouched blocks are shared, not copied.
  std::size_t shared = 0;
  first.layer().for_each(
      [&](const TsdfLayer::Entry& e) { shared += second.layer().block(e.index) == e.block.get(); });
  EXPECT_EQ(shared, first.block_count() - r.copied_blocks);
  // Without a snapshot in between, blocks are changed in place (no copies).
  const IntegrationResult again = map.integrate(frames[1]);
  const IntegrationResult in_place = map.integrate(frames[1]);
  EXPECT_GT(again.copied_blocks, 0u);
  EXPECT_GT(in_place.updated_blocks, 0u);
  EXPECT_EQ(in_place.copied_blocks, 0u);
  EXPECT_EQ(checksum(first), before);
}

TEST(MapSnapshot, SnapshotsStayUnchangedWhileMappingContinues) {
  const auto frames = room_frames(24);
  std::mutex mutex;  // guards `published` only (stands in for the runtime's LatestSlot)
  std::shared_ptr<const MapSnapshot> published;
  std::atomic<bool> done{false};
  std::atomic<int> taken{0};  // snapshots the reader has picked up so far
  std::atomic<int> mismatches{0};
  std::vector<std::pair<std::uint64_t, std::uint64_t>> seen;  // (integration count, checksum)

  std::thread reader([&] {
    std::vector<std::shared_ptr<const MapSnapshot>> held;
    std::vector<std::uint64_t> sums;
    while (!done.load(std::memory_order_acquire)) {
      std::shared_ptr<const MapSnapshot> s;
      {
        std::lock_guard<std::mutex> lock(mutex);
        s = published;
      }
      if (s && (held.empty() || held.back() != s)) {
        held.push_back(s);
        sums.push_back(checksum(*s));
        taken.fetch_add(1, std::memory_order_release);
      }
      // Everything held so far must still read the same while the mapper keeps writing.
      for (std::size_t i = 0; i < held.size(); i += 3)
        if (checksum(*held[i]) != sums[i]) mismatches.fetch_add(1);
    }
    for (std::size_t i = 0; i < held.size(); ++i) {
      if (checksum(*held[i]) != sums[i]) mismatches.fetch_add(1);
      seen.emplace_back(held[i]->integration_count(), sums[i]);
    }
  });

  TsdfMap map(room_config());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_TRUE(map.integrate(frames[i]).ok());
    auto s = std::make_shared<const MapSnapshot>(map.snapshot());
    {
      std::lock_guard<std::mutex> lock(mutex);
      published = std::move(s);
    }
    // The mapper can finish all frames before the reader thread is first scheduled; wait until the
    // reader holds the first snapshot so that it is read while the remaining frames are written.
    if (i == 0)
      while (taken.load(std::memory_order_acquire) == 0) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  reader.join();
  EXPECT_EQ(mismatches.load(), 0);
  ASSERT_FALSE(seen.empty());
  // Each snapshot the reader saw is exactly the map after a whole number of frames.
  for (const auto& [count, sum] : seen) {
    TsdfMap replay(room_config());
    for (std::uint64_t i = 0; i < count; ++i) ASSERT_TRUE(replay.integrate(frames[i]).ok());
    EXPECT_EQ(checksum(replay.snapshot()), sum) << "after " << count << " frames";
  }
}

TEST(MapSnapshot, EmptySnapshotReadsUnseen) {
  const MapSnapshot s;
  EXPECT_EQ(s.block_count(), 0u);
  EXPECT_EQ(s.state_at(Vec3(0.1, 0.2, 0.3)), VoxelState::kUnseen);
  EXPECT_FALSE(s.sdf_at(Vec3(0.1, 0.2, 0.3)).has_value());
  EXPECT_FALSE(s.is_ball_free(Vec3::Zero(), 0.1));
}

}  // namespace
}  // namespace vantage::mapping
