#include "vantage/view_selection/frontier_clusters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "room_walk.hpp"
#include "vantage/mapping/mesh.hpp"

namespace vantage::view_selection {
namespace {

using Partition = std::set<std::vector<ClusterCell>>;

Partition partition(const FrontierClusters& c) {
  Partition p;
  for (const FrontierCluster& k : c.clusters()) p.insert(k.cells);
  return p;
}

ViewTarget target_at(const Vec3& p) {
  ViewTarget t;
  t.position_W = p;
  return t;
}

// Targets at the centres of the given cells (cell edge 1 m).
std::vector<ViewTarget> targets_in(const std::vector<ClusterCell>& cells) {
  std::vector<ViewTarget> out;
  for (const ClusterCell& c : cells)
    out.push_back(target_at(Vec3(c.x + 0.5, c.y + 0.5, c.z + 0.5)));
  return out;
}

TEST(FrontierClustersTest, TouchingCellsFormOneClusterAndSeparateOnesTwo) {
  FrontierClusters clusters({1.0, 100.0});
  clusters.update(targets_in({{0, 0, 0}, {1, 1, 1}, {5, 0, 0}}));
  ASSERT_EQ(clusters.clusters().size(), 2u);
  const auto& of = clusters.cluster_of_target();
  EXPECT_EQ(of[0], of[1]);  // corner neighbours
  EXPECT_NE(of[0], of[2]);
  EXPECT_EQ(clusters.clusters()[of[0]].target_count, 2u);
  EXPECT_TRUE(clusters.clusters()[of[0]].centroid_W.isApprox(Vec3(1, 1, 1)));
}

TEST(FrontierClustersTest, ALongComponentIsCutBelowTheMaximumExtent) {
  FrontierClusters clusters({1.0, 3.0});
  std::vector<ClusterCell> line;
  for (int x = 0; x < 10; ++x) line.push_back({x, 0, 0});
  clusters.update(targets_in(line));
  EXPECT_GE(clusters.clusters().size(), 4u);
  for (const FrontierCluster& k : clusters.clusters()) {
    const auto [lo, hi] =
        std::minmax_element(k.cells.begin(), k.cells.end(),
                            [](const ClusterCell& a, const ClusterCell& b) { return a.x < b.x; });
    EXPECT_LE(hi->x - lo->x + 1, 3);
  }
}

TEST(FrontierClustersTest, RemovingABridgeSplitsAndAddingItMergesAgain) {
  FrontierClusters clusters({1.0, 100.0});
  const std::vector<ClusterCell> with_bridge = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  clusters.update(targets_in(with_bridge));
  EXPECT_EQ(clusters.clusters().size(), 1u);
  clusters.update(targets_in({{0, 0, 0}, {2, 0, 0}}));
  EXPECT_EQ(clusters.clusters().size(), 2u);
  clusters.update(targets_in(with_bridge));
  EXPECT_EQ(clusters.clusters().size(), 1u);
}

TEST(FrontierClustersTest, AClusterThatDidNotChangeKeepsItsIdAndIsNotRevisited) {
  FrontierClusters clusters({1.0, 100.0});
  std::vector<ClusterCell> far_away, near;
  for (int x = 0; x < 20; ++x) far_away.push_back({x, 50, 0});
  near = {{0, 0, 0}};
  std::vector<ClusterCell> both = far_away;
  both.push_back(near.front());
  clusters.update(targets_in(both));
  const auto far_id = clusters.clusters()[clusters.cluster_of_target()[0]].id;
  both.push_back({1, 0, 0});  // grows the near cluster only
  clusters.update(targets_in(both));
  EXPECT_EQ(clusters.clusters()[clusters.cluster_of_target()[0]].id, far_id);
  EXPECT_EQ(clusters.stats().cells_added, 1u);
  EXPECT_EQ(clusters.stats().cells_relabeled, 2u);  // the near cluster's two cells, not the 20
}

// Random blobs that grow, shrink and move: the incremental clusters equal the rebuilt ones.
TEST(FrontierClustersTest, IncrementalEqualsRebuiltOnRandomChanges) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(0, 14), coin(0, 3);
  std::set<ClusterCell> cells;
  FrontierClusters incremental({1.0, 4.0}), scratch({1.0, 4.0});
  for (int step = 0; step < 300; ++step) {
    for (int k = 0; k < 6; ++k) {
      const ClusterCell c{coord(rng), coord(rng), coord(rng) % 4};
      if (coin(rng) == 0) {
        cells.erase(c);
      } else {
        cells.insert(c);
      }
    }
    // Now and then a whole slab goes (a room seen at once).
    if (step % 50 == 49) std::erase_if(cells, [](const ClusterCell& c) { return c.x < 5; });
    const std::vector<ViewTarget> targets = targets_in({cells.begin(), cells.end()});
    incremental.update(targets);
    scratch.rebuild(targets);
    ASSERT_EQ(partition(incremental), partition(scratch)) << "step " << step;
    // Each target's cluster holds its cell.
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const FrontierCluster& k = incremental.clusters()[incremental.cluster_of_target()[t]];
      ASSERT_TRUE(std::binary_search(k.cells.begin(), k.cells.end(),
                                     incremental.cell_of(targets[t].position_W)));
    }
  }
}

// The frontier of a reduced run (SIMENV1 at 5 cm, the camera on a path through the room):
// incremental = rebuilt after every frame.
TEST(FrontierClustersTest, IncrementalEqualsRebuiltAfterEveryFrameOfAMappingRun) {
  testing::RoomWalk walk(VANTAGE_SOURCE_DIR);
  FrontierClusters incremental, scratch;
  std::size_t changed = 0, relabeled = 0, cells = 0;
  for (int i = 0; i < 16; ++i) {
    const mapping::LabeledMesh mesh = mapping::mesh_whole_map(walk.step(i));
    std::vector<FrontierTriangle> frontier;
    extract_frontier_triangles(mesh, frontier);
    const std::vector<ViewTarget> targets = extract_view_targets(frontier, 0.1);
    ASSERT_FALSE(targets.empty());
    incremental.update(targets);
    scratch.rebuild(targets);
    ASSERT_EQ(partition(incremental), partition(scratch)) << "frame " << i;
    changed += incremental.stats().cells_added + incremental.stats().cells_removed;
    relabeled += incremental.stats().cells_relabeled;
    cells += incremental.stats().cells;
  }
  EXPECT_GT(changed, 0u);
  EXPECT_LT(relabeled, cells);  // some clusters were left alone
}

TEST(FrontierClustersTest, RejectsBadConfig) {
  EXPECT_THROW(FrontierClusters({0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(FrontierClusters({0.4, -1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::view_selection
