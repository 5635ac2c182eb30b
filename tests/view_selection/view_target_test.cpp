#include "vantage/view_selection/view_target.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "room_walk.hpp"

namespace vantage::view_selection {
namespace {

std::vector<FrontierTriangle> grid_of_triangles(int n, double spacing) {
  std::vector<FrontierTriangle> out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      out.push_back({Vec3(i * spacing + 0.001, j * spacing + 0.001, 1.0), Vec3::UnitZ(), 1e-4});
    }
  }
  return out;
}

TEST(ViewTargetTest, SubsamplesWithMinimumSpacing) {
  const auto tris = grid_of_triangles(20, 0.01);  // 20 cm x 20 cm of 1 cm triangles
  const auto targets = extract_view_targets(tris, 0.05);
  EXPECT_EQ(targets.size(), 16u);  // 4 x 4 cells of 5 cm
  for (const auto& t : targets) {
    EXPECT_NEAR(t.frontier_area_m2, 25 * 1e-4, 1e-9);
    EXPECT_TRUE(t.normal_W.isApprox(Vec3::UnitZ()));
  }
}

TEST(ViewTargetTest, IndependentOfTriangleOrder) {
  auto tris = grid_of_triangles(17, 0.013);
  const auto a = extract_view_targets(tris, 0.05);
  std::mt19937 rng(3);
  std::shuffle(tris.begin(), tris.end(), rng);
  const auto b = extract_view_targets(tris, 0.05);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position_W, b[i].position_W);
    EXPECT_NEAR(a[i].frontier_area_m2, b[i].frontier_area_m2, 1e-12);
  }
}

TEST(ViewTargetTest, DropsSpecksBelowMinimumArea) {
  std::vector<FrontierTriangle> tris = grid_of_triangles(10, 0.01);
  tris.push_back({Vec3(5, 5, 1), Vec3::UnitZ(), 1e-6});
  EXPECT_EQ(extract_view_targets(tris, 0.2, 1e-5).size(), 1u);
  EXPECT_EQ(extract_view_targets(tris, 0.2, 0.0).size(), 2u);
}

TEST(ViewTargetTest, FrontierTrianglesOfAMeshSkipSurfaceAndDegenerateOnes) {
  using mapping::TriangleLabel;
  mapping::LabeledMesh mesh;
  mesh.info = {
      {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f::UnitZ(), 1e-4f, TriangleLabel::kSurface},
      {Eigen::Vector3f(1, 0, 1), Eigen::Vector3f::UnitX(), 2e-4f, TriangleLabel::kFrontier},
      {Eigen::Vector3f(2, 0, 1), Eigen::Vector3f::Zero(), 0.0f, TriangleLabel::kFrontier},
  };
  std::vector<FrontierTriangle> out = {{}, {}, {}, {}};  // refilled, not appended to
  EXPECT_EQ(extract_frontier_triangles(mesh, out), 2u);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].centroid_W, Vec3(1, 0, 1));
  EXPECT_EQ(out[0].normal_W, Vec3::UnitX());
  EXPECT_NEAR(out[0].area_m2, 2e-4, 1e-9);
}

void expect_same_targets(const std::vector<ViewTarget>& a, const std::vector<ViewTarget>& b,
                         const std::string& where) {
  ASSERT_EQ(a.size(), b.size()) << where;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].position_W, b[i].position_W) << where << ", target " << i;
    ASSERT_EQ(a[i].normal_W, b[i].normal_W) << where << ", target " << i;
    ASSERT_EQ(a[i].frontier_area_m2, b[i].frontier_area_m2) << where << ", target " << i;
    ASSERT_EQ(a[i].id, b[i].id) << where;
    ASSERT_EQ(a[i].triangle, b[i].triangle) << where << ", target " << i;
  }
}

// The incremental mesher's changes fed to the index give, after every frame of a reduced run
// (SIMENV1 at 5 cm, the camera walking through the room), exactly what extraction from the whole
// mesh gives, with only some cells computed again.
TEST(ViewTargetIndexTest, FollowsTheIncrementalMesherExactlyAfterEveryFrame) {
  testing::RoomWalk walk(VANTAGE_SOURCE_DIR);
  mapping::IncrementalMesher mesher(1);
  ViewTargetIndex index(0.1, 1e-4);
  std::size_t recomputed = 0, cells = 0;
  for (int i = 0; i < 16; ++i) {
    const mapping::LabeledMesh& mesh = mesher.update(walk.step(i));
    index.update(mesh, mesher.last_change());
    std::vector<FrontierTriangle> frontier;
    const std::size_t labels = extract_frontier_triangles(mesh, frontier);
    EXPECT_EQ(index.frontier_labels(), labels) << "frame " << i;
    EXPECT_EQ(index.frontier_triangles(), frontier.size()) << "frame " << i;
    const std::vector<ViewTarget> expected = extract_view_targets(frontier, 0.1, 1e-4);
    ASSERT_FALSE(expected.empty());
    expect_same_targets(index.targets(), expected, "frame " + std::to_string(i));
    if (i > 0) {
      recomputed += index.cells_recomputed();
      cells += expected.size();
    }
  }
  EXPECT_LT(recomputed, cells);  // not everything, every time
}

TEST(ViewTargetIndexTest, RebuildsWhenTheChangeDoesNotStartFromItsMesh) {
  testing::RoomWalk walk(VANTAGE_SOURCE_DIR);
  mapping::IncrementalMesher mesher(1);
  const mapping::LabeledMesh& first = mesher.update(walk.step(0));
  ViewTargetIndex index(0.1);
  index.rebuild(first);
  (void)mesher.update(walk.step(1));
  (void)mesher.update(walk.step(2));  // the index missed frame 1's change
  const mapping::LabeledMesh& mesh = mesher.mesh();
  mapping::MeshChange stale = mesher.last_change();
  stale.previous_size = first.size() + 1;  // not the size the index holds
  index.update(mesh, stale);
  std::vector<FrontierTriangle> frontier;
  extract_frontier_triangles(mesh, frontier);
  expect_same_targets(index.targets(), extract_view_targets(frontier, 0.1), "rebuilt");
}

TEST(ViewTargetIndexTest, RejectsBadSpacing) {
  EXPECT_THROW(ViewTargetIndex(0.0), std::invalid_argument);
  EXPECT_THROW(ViewTargetIndex(0.1, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::view_selection
