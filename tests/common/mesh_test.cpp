#include "vantage/common/mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>

#include "test_files.hpp"

namespace vantage {
namespace {

using testing::TempDir;

// Signed volume by the divergence theorem: positive for a closed outward-wound mesh.
double signed_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const Triangle& t : m.triangles) {
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  }
  return v;
}

// Every edge used exactly twice, in opposite directions: closed and consistently wound.
bool closed_and_consistent(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> edges;
  for (const Triangle& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [e, n] : edges) {
    if (n != 1) return false;
    auto it = edges.find({e.second, e.first});
    if (it == edges.end() || it->second != 1) return false;
  }
  return true;
}

TEST(Mesh, PrimitivesAreClosedOutwardAndHaveTheRightVolume) {
  const TriangleMesh box = make_box(Vec3(0.2, 0.3, 0.4));
  EXPECT_TRUE(closed_and_consistent(box));
  EXPECT_NEAR(signed_volume(box), 0.024, 1e-12);
  EXPECT_NEAR(box.total_area(), 2 * (0.06 + 0.08 + 0.12), 1e-12);

  const TriangleMesh inward = make_inward_box(Vec3(2, 2, 2));
  EXPECT_TRUE(closed_and_consistent(inward));
  EXPECT_NEAR(signed_volume(inward), -8.0, 1e-12);

  const TriangleMesh cyl = make_cylinder(0.05, 0.2, 64);
  EXPECT_TRUE(closed_and_consistent(cyl));
  EXPECT_NEAR(signed_volume(cyl), std::numbers::pi * 0.05 * 0.05 * 0.2, 0.01 * 0.00157);
  EXPECT_NEAR(cyl.bounds().min_m.z(), -0.1, 1e-12);

  const TriangleMesh sphere = make_sphere(0.1);
  EXPECT_TRUE(closed_and_consistent(sphere));
  EXPECT_NEAR(signed_volume(sphere), 4.0 / 3.0 * std::numbers::pi * 1e-3, 0.02 * 4.19e-3);
  EXPECT_NEAR(sphere.bounds().min_m.z(), -0.1, 1e-12);  // the pole rests exactly at -r
}

TEST(Mesh, LoadsTheShippedObjAndPly) {
  const TriangleMesh pyramid = load_mesh_file(testing::scene_path("meshes/pyramid.obj"));
  EXPECT_EQ(pyramid.vertices.size(), 5u);
  EXPECT_EQ(pyramid.triangles.size(), 6u);  // quad base triangulated + 4 sides
  EXPECT_TRUE(closed_and_consistent(pyramid));
  EXPECT_NEAR(signed_volume(pyramid), 0.04 * 0.18 / 3.0, 1e-9);

  const TriangleMesh prism = load_mesh_file(testing::scene_path("meshes/prism.ply"));
  EXPECT_EQ(prism.vertices.size(), 12u);
  EXPECT_EQ(prism.triangles.size(), 2u * 4u + 6u * 2u);
  EXPECT_TRUE(closed_and_consistent(prism));
  EXPECT_GT(signed_volume(prism), 0.0);
}

TEST(Mesh, BinaryPlyRoundTripsLittleAndBigEndian) {
  TempDir dir("mesh");
  const TriangleMesh cyl = make_cylinder(0.1, 0.3, 12);
  write_ply(dir.path() / "c.ply", cyl, /*binary=*/true);
  const TriangleMesh back = load_ply(dir.path() / "c.ply");
  ASSERT_EQ(back.vertices.size(), cyl.vertices.size());
  ASSERT_EQ(back.triangles.size(), cyl.triangles.size());
  for (std::size_t i = 0; i < cyl.vertices.size(); ++i) {
    EXPECT_LT((back.vertices[i] - cyl.vertices[i]).norm(), 1e-6);
  }
  EXPECT_EQ(back.triangles, cyl.triangles);

  write_ply(dir.path() / "a.ply", cyl, /*binary=*/false);
  EXPECT_EQ(load_ply(dir.path() / "a.ply").triangles, cyl.triangles);

  // Big-endian, double coordinates, an extra per-vertex property and an extra element.
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\n"
      "property double y\nproperty double z\nproperty uchar red\nelement face 1\n"
      "property list uchar uint vertex_indices\nelement extra 1\nproperty short w\nend_header\n";
  auto put_be = [&](const auto& value) {
    char b[sizeof(value)];
    std::memcpy(b, &value, sizeof(value));
    std::reverse(b, b + sizeof(value));
    bytes.append(b, sizeof(value));
  };
  const double xyz[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  for (const auto& v : xyz) {
    for (double c : v) put_be(c);
    put_be(static_cast<std::uint8_t>(7));
  }
  put_be(static_cast<std::uint8_t>(3));
  for (std::uint32_t i : {0u, 1u, 2u}) put_be(i);
  put_be(static_cast<std::int16_t>(5));
  std::ofstream(dir.path() / "be.ply", std::ios::binary) << bytes;
  const TriangleMesh be = load_ply(dir.path() / "be.ply");
  ASSERT_EQ(be.triangles.size(), 1u);
  EXPECT_EQ(be.vertices[2], Vec3(0, 2, 0));
  EXPECT_NEAR(be.area(0), 1.0, 1e-12);
}

TEST(Mesh, MalformedFilesThrowNamingTheFile) {
  TempDir dir("mesh-bad");
  auto expect_error = [&](const std::string& name, const std::string& text,
                          const std::string& why) {
    std::ofstream(dir.path() / name) << text;
    try {
      load_mesh_file(dir.path() / name);
      FAIL() << name << ": no exception";
    } catch (const MeshError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
      EXPECT_NE(msg.find(why), std::string::npos) << msg;
    }
  };
  expect_error("trunc.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
               "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
               "end_header\n0 0 0\n1 0 0\n",
               "truncated");
  expect_error("index.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
               "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
               "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n",
               "out of range");
  expect_error("nomagic.ply", "hello\n", "magic");
  expect_error("empty.obj", "# nothing\nv 0 0 0\n", "no triangles");
  expect_error("mesh.stl", "solid x\n", "unsupported");
  EXPECT_THROW(load_mesh_file(dir.path() / "missing.obj"), MeshError);
}

}  // namespace
}  // namespace vantage
