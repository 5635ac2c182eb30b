#include "vantage/view_selection/view_target.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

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

}  // namespace
}  // namespace vantage::view_selection
