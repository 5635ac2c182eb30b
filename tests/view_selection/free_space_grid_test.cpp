#include "vantage/view_selection/free_space_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "small_world.hpp"

namespace vantage::view_selection {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A map over [0, 1]^3 in which exactly the listed 0.1 m cells are free (a ball is free when its
// centre's cell is): exact control over the grid's topology.
class CellWorld final : public MapQueries {
 public:
  std::set<std::array<int, 3>> free_cells;
  mutable int ball_queries = 0;

  static Vec3 centre(int x, int y, int z) { return Vec3(x + 0.5, y + 0.5, z + 0.5) * 0.1; }
  void fill() {
    for (int z = 0; z < 10; ++z)
      for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) free_cells.insert({x, y, z});
  }
  bool free_at(const Vec3& p) const {
    const std::array<int, 3> c{static_cast<int>(std::floor(p.x() * 10)),
                               static_cast<int>(std::floor(p.y() * 10)),
                               static_cast<int>(std::floor(p.z() * 10))};
    return free_cells.count(c) > 0;
  }
  double voxel_size_m() const override { return 0.02; }
  Aabb bounds_m() const override { return {Vec3::Zero(), Vec3::Ones()}; }
  bool is_unseen(const Vec3& p) const override { return !free_at(p); }
  bool is_ball_free(const Vec3& c, double) const override {
    ++ball_queries;
    return free_at(c);
  }
  SegmentHit cast_segment(const Vec3&, const Vec3&) const override { return SegmentHit::kSurface; }
};

double length(FreeSpaceGrid& grid, const MapQueries& map, const Vec3& from, const Vec3& to) {
  grid.compute_distances(map, from);
  return grid.path_length_to(to);
}

TEST(FreeSpaceGridTest, FreeSpacePathsAreStraightOrDiagonal) {
  CellWorld world;
  world.fill();
  FreeSpaceGrid grid;
  EXPECT_NEAR(length(grid, world, CellWorld::centre(1, 1, 1), CellWorld::centre(7, 1, 1)), 0.6,
              1e-12);
  EXPECT_NEAR(length(grid, world, CellWorld::centre(1, 1, 1), CellWorld::centre(4, 4, 1)),
              0.3 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(length(grid, world, CellWorld::centre(1, 1, 1), CellWorld::centre(3, 3, 3)),
              0.2 * std::sqrt(3.0), 1e-12);
}

TEST(FreeSpaceGridTest, DiagonalsDoNotCutCorners) {
  // An L-shaped corridor: along x from (0, 0) to (3, 0), then along y to (3, 3).
  CellWorld world;
  for (int x = 0; x <= 3; ++x) world.free_cells.insert({x, 0, 0});
  for (int y = 1; y <= 3; ++y) world.free_cells.insert({3, y, 0});
  FreeSpaceGrid grid;
  // (2, 0) -> (3, 1) would cut the blocked corner (2, 1): the path turns at (3, 0).
  EXPECT_NEAR(length(grid, world, CellWorld::centre(0, 0, 0), CellWorld::centre(3, 3, 0)), 0.6,
              1e-12);
  world.free_cells.insert({2, 1, 0});
  FreeSpaceGrid opened;
  EXPECT_NEAR(length(opened, world, CellWorld::centre(0, 0, 0), CellWorld::centre(3, 3, 0)),
              0.4 + std::sqrt(0.02), 1e-12);
}

TEST(FreeSpaceGridTest, SeparatedSpaceIsUnreachableAndNearGoalsJoinDirectly) {
  CellWorld world;
  world.fill();
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < 10; ++y) world.free_cells.erase({5, y, z});  // a wall at x = 0.5 .. 0.6
  FreeSpaceGrid grid;
  EXPECT_EQ(length(grid, world, CellWorld::centre(1, 1, 1), CellWorld::centre(8, 1, 1)), kInf);
  // A goal within one cell of the source needs no node (a turn in place, a small step).
  const Vec3 source = CellWorld::centre(5, 1, 1);
  world.free_cells.clear();
  FreeSpaceGrid empty;
  EXPECT_NEAR(length(empty, world, source, source + Vec3(0.05, 0, 0)), 0.05, 1e-12);
  EXPECT_EQ(length(empty, world, source, source + Vec3(0.15, 0, 0)), kInf);
  EXPECT_FALSE(empty.is_free_cell(world, source));
}

TEST(FreeSpaceGridTest, TheSearchEvaluatesOnlyWhatItReaches) {
  CellWorld world;  // a free 3 x 3 x 3 block in a 10 x 10 x 10 grid
  for (int z = 2; z <= 4; ++z)
    for (int y = 2; y <= 4; ++y)
      for (int x = 2; x <= 4; ++x) world.free_cells.insert({x, y, z});
  FreeSpaceGrid grid;
  EXPECT_NEAR(length(grid, world, CellWorld::centre(2, 2, 2), CellWorld::centre(4, 2, 2)), 0.2,
              1e-12);
  EXPECT_EQ(grid.last_stats().cells, 1000u);
  EXPECT_EQ(grid.last_stats().cells_settled, 27u);
  EXPECT_LE(grid.last_stats().cells_evaluated, 5u * 5u * 5u);  // the block and its shell
  EXPECT_EQ(static_cast<std::size_t>(world.ball_queries), grid.last_stats().cells_evaluated);
  EXPECT_EQ(grid.path_length_to(CellWorld::centre(7, 7, 7)), kInf);
  EXPECT_EQ(FreeSpaceGrid().path_length_to(CellWorld::centre(2, 2, 2)), kInf);  // no search yet
  // The CellWorld cannot tell what changed: the next search starts over.
  (void)length(grid, world, CellWorld::centre(2, 2, 2), CellWorld::centre(4, 2, 2));
  EXPECT_TRUE(grid.last_stats().cache_reset);
}

TEST(FreeSpaceGridTest, CachedValidityFollowsTheMapAsItChanges) {
  // Each snapshot of the small world adds a frame; a grid kept across them must give what a
  // fresh grid gives on each, while evaluating fewer cells once it has a cache.
  const testing::SmallWorld& w = testing::small_world();
  std::vector<Vec3> goals;
  for (const CandidatePose& c : w.candidates) goals.push_back(c.T_W_C.translation());
  const Vec3 source = w.T_W_C_start.translation();
  FreeSpaceGrid kept;
  std::size_t reached_last = 0;
  for (std::size_t i = 0; i < w.snapshots.size(); ++i) {
    const SnapshotQueries map(w.snapshots[i]);
    std::vector<double> cached, fresh;
    kept.compute_distances(map, source);
    FreeSpaceGrid once;
    once.compute_distances(map, source);
    for (const Vec3& g : goals) {
      cached.push_back(kept.path_length_to(g));
      fresh.push_back(once.path_length_to(g));
    }
    EXPECT_EQ(cached, fresh) << "snapshot " << i;
    EXPECT_EQ(kept.last_stats().cache_reset, i == 0);
    if (i > 0) {
      EXPECT_GT(kept.last_stats().cells_invalidated, 0u);
      EXPECT_LT(kept.last_stats().cells_evaluated, once.last_stats().cells_evaluated);
    }
    reached_last = static_cast<std::size_t>(
        std::count_if(fresh.begin(), fresh.end(), [](double d) { return std::isfinite(d); }));
  }
  EXPECT_GT(reached_last, 100u);          // the case has reachable candidates ...
  EXPECT_LT(reached_last, goals.size());  // ... and unreachable ones
}

TEST(FreeSpaceGridTest, RejectsBadConfigs) {
  EXPECT_THROW(FreeSpaceGrid(FreeSpaceGridConfig{0.0, 0.1}), std::invalid_argument);
  EXPECT_THROW(FreeSpaceGrid(FreeSpaceGridConfig{0.1, -0.1}), std::invalid_argument);
  EXPECT_THROW(FreeSpaceGrid(FreeSpaceGridConfig{std::nan(""), 0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::view_selection
