#include "vantage/mapping/mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <tuple>

#include "synthetic_frames.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/mapping/tsdf_map.hpp"

namespace vantage::mapping {
namespace {

using testing::render;
using testing::small_camera;

// Edge (sorted vertex pair) -> number of triangles using it.
std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_use(const LabeledMesh& m,
                                                                TriangleLabel only) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> use;
  for (std::size_t t = 0; t < m.size(); ++t) {
    if (m.info[t].label != only) continue;
    const auto& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  }
  return use;
}

// Triangles as sorted vertex-position triples (rounded to 1e-5 m) + label, order-independent.
using TriKey = std::tuple<std::array<std::array<long, 3>, 3>, int>;
std::vector<TriKey> canonical(const LabeledMesh& m) {
  std::vector<TriKey> out;
  for (std::size_t t = 0; t < m.size(); ++t) {
    std::array<std::array<long, 3>, 3> v;
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) v[k][a] = std::lround(m.vertices_m[m.triangles[t][k]][a] * 1e5);
    // Rotate so that the smallest vertex comes first (keeps the winding).
    const int first = static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
    std::rotate(v.begin(), v.begin() + first, v.end());
    out.emplace_back(v, static_cast<int>(m.info[t].label));
  }
  std::sort(out.begin(), out.end());
  return out;
}

void expect_valid_indices(const LabeledMesh& m) {
  ASSERT_EQ(m.info.size(), m.triangles.size());
  ASSERT_EQ(m.vertex_colors.size(), m.vertices_m.size());
  for (const auto& tri : m.triangles)
    for (std::uint32_t i : tri) ASSERT_LT(i, m.vertices_m.size());
}

// Valid indices, every vertex used by a triangle (no leftover of a removed piece), and each
// triangle's info describing the triangle its slot holds (centroid, area; normal when defined).
void expect_consistent(const LabeledMesh& m) {
  expect_valid_indices(m);
  if (::testing::Test::HasFatalFailure()) return;
  std::vector<char> used(m.vertices_m.size(), 0);
  std::size_t bad_info = 0;
  for (std::size_t t = 0; t < m.size(); ++t) {
    const auto& tri = m.triangles[t];
    for (std::uint32_t i : tri) used[i] = 1;
    const Eigen::Vector3f& p0 = m.vertices_m[tri[0]];
    const Eigen::Vector3f& p1 = m.vertices_m[tri[1]];
    const Eigen::Vector3f& p2 = m.vertices_m[tri[2]];
    const Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
    const TriangleInfo& info = m.info[t];
    bad_info += (info.centroid_m - (p0 + p1 + p2) / 3.0f).norm() > 1e-6f ||
                std::abs(info.area_m2 - 0.5f * n.norm()) > 1e-7f ||
                (n.norm() > 1e-9f && info.normal.dot(n.normalized()) < 0.999f);
  }
  EXPECT_EQ(bad_info, 0u);
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0) << "unused vertices";
}

// The vertex positions with their colors, sorted: equal for two meshes when they have the same
// vertices, each once (the same sharing), in whatever order.
std::vector<std::array<float, 6>> sorted_vertices(const LabeledMesh& m) {
  std::vector<std::array<float, 6>> out;
  for (std::size_t i = 0; i < m.vertices_m.size(); ++i) {
    const Eigen::Vector3f& p = m.vertices_m[i];
    const Rgb8& c = m.vertex_colors[i];
    out.push_back({p.x(), p.y(), p.z(), static_cast<float>(c[0]), static_cast<float>(c[1]),
                   static_cast<float>(c[2])});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Same triangles (positions, winding, label) and the same shared vertices, up to order.
void expect_same_mesh(const LabeledMesh& expected, const LabeledMesh& actual,
                      const std::string& what) {
  expect_valid_indices(expected);
  expect_valid_indices(actual);
  if (::testing::Test::HasFatalFailure()) return;
  ASSERT_EQ(expected.size(), actual.size()) << what;
  EXPECT_EQ(canonical(expected), canonical(actual)) << what;
  ASSERT_EQ(expected.vertices_m.size(), actual.vertices_m.size()) << what;
  EXPECT_EQ(sorted_vertices(expected), sorted_vertices(actual)) << what;
}

// --- flat wall ----------------------------------------------------------------------------------

constexpr double kWallX = 2.013;

TEST(Mesh, FlatWallSurfaceOnTheWallAndFrontierAlongTheSeenBoundary) {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -2.5, -2.5), Vec3(3.0, 2.5, 2.5)};
  c.threads = 2;
  TsdfMap map(c);
  const double hfov = 50.0;
  const CameraIntrinsics K = small_camera(80, 60, hfov);
  ASSERT_TRUE(map.integrate(render(K, testing::pose_looking(Vec3::Zero(), Vec3::UnitX()),
                                   [](const Vec3& o, const Vec3& d) {
                                     return testing::hit_plane(o, d, 0, kWallX);
                                   }))
                  .ok());
  const MapSnapshot snap = map.snapshot();
  IncrementalMesher mesher(2);
  const LabeledMesh& mesh = mesher.update(snap);
  expect_valid_indices(mesh);
  const double vs = c.voxel_size_m;
  // Seen rectangle on the wall.
  const double half_y = kWallX * (0.5 * K.width_px) / K.fx_px;
  const double half_z = kWallX * (0.5 * K.height_px) / K.fy_px;
  std::size_t surface = 0, frontier_at_border = 0, frontier_on_wall_inside = 0;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const TriangleInfo& info = mesh.info[t];
    const Eigen::Vector3f& p = info.centroid_m;
    if (info.label == TriangleLabel::kSurface) {
      ++surface;
      for (std::uint32_t i : mesh.triangles[t])
        EXPECT_NEAR(mesh.vertices_m[i].x(), kWallX, 0.5 * vs);
      EXPECT_LT(info.normal.x(), -0.9f);  // towards the camera (free space)
      continue;
    }
    const double border_dist = std::min(half_y - std::abs(p.y()), half_z - std::abs(p.z()));
    if (std::abs(p.x() - kWallX) < 2 * vs) {
      if (std::abs(border_dist) < 2.5 * vs) ++frontier_at_border;
      if (border_dist > 4 * vs) ++frontier_on_wall_inside;
    }
  }
  EXPECT_GT(surface, 1000u);
  EXPECT_GT(frontier_at_border, 50u);
  EXPECT_EQ(frontier_on_wall_inside, 0u);
  EXPECT_GT(mesh.count(TriangleLabel::kFrontier), 200u);
}

TEST(Mesh, FrontierNormalsPointIntoFreeSpaceAndSharedVerticesJoinTheLabels) {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -2.5, -2.5), Vec3(3.0, 2.5, 2.5)};
  TsdfMap map(c);
  ASSERT_TRUE(map.integrate(render(small_camera(80, 60, 50.0),
                                   testing::pose_looking(Vec3::Zero(), Vec3::UnitX()),
                                   [](const Vec3& o, const Vec3& d) {
                                     return testing::hit_plane(o, d, 0, kWallX);
                                   }))
                  .ok());
  const MapSnapshot snap = map.snapshot();
  const LabeledMesh mesh = mesh_whole_map(snap);
  const double vs = c.voxel_size_m;
  std::size_t checked = 0, into_free = 0;
  std::vector<int> label_mask(mesh.vertices_m.size(), 0);
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    for (std::uint32_t i : mesh.triangles[t])
      label_mask[i] |= 1 << static_cast<int>(mesh.info[t].label);
    const TriangleInfo& info = mesh.info[t];
    if (info.label != TriangleLabel::kFrontier || info.area_m2 < 1e-4f) continue;
    const Vec3 p = info.centroid_m.cast<double>();
    const Vec3 n = info.normal.cast<double>();
    ++checked;
    const TsdfVoxel* front = snap.voxel(snap.voxel_index(p + 0.8 * vs * n));
    const TsdfVoxel* back = snap.voxel(snap.voxel_index(p - 0.8 * vs * n));
    if (front && front->weight > 0 && (!back || back->weight == 0)) ++into_free;
  }
  ASSERT_GT(checked, 100u);
  EXPECT_GT(static_cast<double>(into_free) / checked, 0.9);
  // Some vertices are shared by a surface and a frontier triangle.
  EXPECT_GT(std::count(label_mask.begin(), label_mask.end(), 3), 20);
}

// --- closed box seen from inside ---------------------------------------------------------------

TEST(Mesh, ClosedBoxFromInsideHasNoFrontierAndIsWatertight) {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -1.0, -1.0), Vec3(1.0, 1.0, 1.0)};
  c.threads = 2;
  TsdfMap map(c);
  const Vec3 lo(-0.613, -0.587, -0.552), hi(0.571, 0.606, 0.633);
  const auto box = [&](const Vec3& o, const Vec3& d) {
    return testing::hit_box_inside(o, d, lo, hi);
  };
  const CameraIntrinsics K = small_camera(96, 96, 100.0);
  const Vec3 eye(0.01, -0.02, 0.03);
  for (const Vec3& f : std::vector<Vec3>{Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0),
                                         Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)})
    ASSERT_TRUE(map.integrate(render(K, testing::pose_looking(eye, f), box)).ok());
  const MapSnapshot snap = map.snapshot();
  const LabeledMesh whole = mesh_whole_map(snap);
  IncrementalMesher mesher(2);
  const LabeledMesh& mesh = mesher.update(snap);
  expect_valid_indices(mesh);
  EXPECT_EQ(mesh.count(TriangleLabel::kFrontier), 0u);
  ASSERT_GT(mesh.size(), 1000u);
  const auto use = edge_use(mesh, TriangleLabel::kSurface);
  std::size_t bad = 0;
  for (const auto& [edge, n] : use) bad += n != 2;
  EXPECT_EQ(bad, 0u) << "edges not shared by exactly two triangles, of " << use.size();
  // Closed surface: V - E + F = 2 (a sphere), and every vertex is used.
  std::vector<char> used(mesh.vertices_m.size(), 0);
  for (const auto& tri : mesh.triangles)
    for (std::uint32_t i : tri) used[i] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  EXPECT_EQ(static_cast<long>(mesh.vertices_m.size()) - static_cast<long>(use.size()) +
                static_cast<long>(mesh.size()),
            2);
  EXPECT_EQ(canonical(whole), canonical(mesh));
  // Total area close to the box's.
  double area = 0.0;
  for (const TriangleInfo& i : mesh.info) area += i.area_m2;
  const Vec3 s = hi - lo;
  EXPECT_NEAR(area, 2 * (s.x() * s.y() + s.y() * s.z() + s.x() * s.z()), 0.5);
}

// --- table seen from above ---------------------------------------------------------------------

TEST(Mesh, TableSeenFromAboveHasFrontierUnderItsEdge) {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.5, -1.5, -0.2), Vec3(1.5, 1.5, 2.3)};
  c.threads = 2;
  TsdfMap map(c);
  const Vec3 top_lo(-0.4, -0.3, 0.70), top_hi(0.4, 0.3, 0.75);
  const auto scene = [&](const Vec3& o, const Vec3& d) {
    return std::min(testing::hit_box_outside(o, d, top_lo, top_hi),
                    testing::hit_plane(o, d, 2, 0.0));
  };
  ASSERT_TRUE(
      map.integrate(render(small_camera(120, 90, 62.0),
                           testing::pose_looking(Vec3(0.0, 0.0, 2.0), -Vec3::UnitZ()), scene))
          .ok());
  const MapSnapshot snap = map.snapshot();
  EXPECT_EQ(snap.state_at(Vec3(0.3, 0.0, 0.3)), VoxelState::kUnseen);  // under the table
  EXPECT_EQ(snap.state_at(Vec3(0.7, 0.0, 0.3)), VoxelState::kFree);    // beside it
  IncrementalMesher mesher;
  const LabeledMesh& mesh = mesher.update(snap);
  std::size_t under_edge = 0, pointing_out = 0;
  for (const TriangleInfo& i : mesh.info) {
    const Eigen::Vector3f& p = i.centroid_m;
    if (i.label != TriangleLabel::kFrontier) continue;
    if (p.z() > 0.1f && p.z() < 0.6f && std::abs(p.y()) < 0.2f && p.x() > 0.35f && p.x() < 0.7f) {
      ++under_edge;
      pointing_out += i.normal.x() > 0.3f;
    }
  }
  EXPECT_GT(under_edge, 20u);
  EXPECT_GT(pointing_out, under_edge * 8 / 10);
  // The table top itself is surface.
  std::size_t top = 0;
  for (const TriangleInfo& i : mesh.info)
    top += i.label == TriangleLabel::kSurface && std::abs(i.centroid_m.z() - 0.75f) < 0.03f &&
           std::abs(i.centroid_m.x()) < 0.3f && i.normal.z() > 0.9f;
  EXPECT_GT(top, 50u);
}

// A 4 cm table top at 2 cm voxels with a 2-voxel truncation, seen from above and carved below by
// rays that pass under it from the side: the field crosses zero at the underside although no ray
// measured it. With unmeasured_surfaces_are_frontier that crossing is frontier until a view from
// below measures it; without, it is surface from the start.
TEST(Mesh, UnderSideOfAThinTopIsFrontierUntilMeasured) {
  const Vec3 top_lo(-0.3, -0.3, 0.70), top_hi(0.3, 0.3, 0.74);
  const auto scene = [&](const Vec3& o, const Vec3& d) {
    return std::min({testing::hit_box_outside(o, d, top_lo, top_hi),
                     testing::hit_plane(o, d, 2, 0.0), testing::hit_plane(o, d, 0, 1.4)});
  };
  const CameraIntrinsics K = small_camera(160, 120, 60.0, 0.1, 4.0);
  const DepthFrame above = render(K, testing::pose_looking(Vec3(0, 0, 1.6), -Vec3::UnitZ()), scene);
  const DepthFrame side =
      render(K, testing::pose_looking(Vec3(-1.2, 0, 0.66), Vec3::UnitX()), scene);
  const DepthFrame below =
      render(K, testing::pose_looking(Vec3(0.05, 0.02, 0.15), Vec3::UnitZ()), scene);
  // Underside triangles of the middle of the top: (frontier, surface).
  auto underside = [&](const LabeledMesh& mesh) {
    std::pair<std::size_t, std::size_t> n{0, 0};
    for (const TriangleInfo& i : mesh.info) {
      const Eigen::Vector3f& p = i.centroid_m;
      if (std::abs(p.z() - 0.70f) > 0.015f || std::abs(p.x()) > 0.2f || std::abs(p.y()) > 0.2f ||
          i.normal.z() > -0.9f) {
        continue;
      }
      ++(i.label == TriangleLabel::kFrontier ? n.first : n.second);
    }
    return n;
  };
  for (const bool unmeasured : {false, true}) {
    TsdfMap map(
        testing::thin_object_config({Vec3(-1.5, -1.0, -0.1), Vec3(1.5, 1.0, 1.7)}, unmeasured));
    ASSERT_TRUE(map.integrate(above).ok());
    ASSERT_TRUE(map.integrate(side).ok());
    IncrementalMesher mesher;
    const auto seen = underside(mesher.update(map.snapshot()));
    EXPECT_EQ(seen, underside(mesh_whole_map(map.snapshot()))) << unmeasured;
    if (!unmeasured) {
      EXPECT_EQ(seen.first, 0u);
      EXPECT_GT(seen.second, 100u);
      continue;
    }
    EXPECT_GT(seen.first, 100u);
    EXPECT_LT(seen.second, seen.first / 10);
    ASSERT_TRUE(map.integrate(below).ok());
    const auto measured = underside(mesher.update(map.snapshot()));
    EXPECT_LT(measured.first, seen.first / 10);
    EXPECT_GT(measured.second, 100u);
  }
}

// --- bounds' faces are never frontier -----------------------------------------------------------

// 5 cm voxels, bounds 1 m ahead of a camera at the origin looking along +x.
MapConfig bounds_ahead_config() {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-0.5, -0.6, -0.6), Vec3(1.0, 0.6, 0.6)};
  return c;
}

TEST(Mesh, BoundsFacesAreNeverFrontier) {
  const MapConfig c = bounds_ahead_config();  // the frustum leaves the bounds
  TsdfMap map(c);
  // No wall at all within range: readings only from a far plane outside the bounds.
  ASSERT_TRUE(
      map.integrate(
             render(small_camera(80, 60, 70.0), testing::pose_looking(Vec3::Zero(), Vec3::UnitX()),
                    [](const Vec3& o, const Vec3& d) { return testing::hit_plane(o, d, 0, 3.0); }))
          .ok());
  const MapSnapshot snap = map.snapshot();
  const LabeledMesh mesh = IncrementalMesher().update(snap);
  const LabeledMesh whole = mesh_whole_map(snap);
  expect_consistent(mesh);
  expect_same_mesh(whole, mesh, "bounds");
  const Aabb& b = c.bounds_m;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    ASSERT_EQ(mesh.info[t].label, TriangleLabel::kFrontier);
    for (std::uint32_t i : mesh.triangles[t])
      EXPECT_TRUE(b.contains(mesh.vertices_m[i].cast<double>(), 1e-6));
  }
  EXPECT_GT(mesh.size(), 0u);  // the frustum's sides inside the bounds remain
  // With frontier_on_bounds, within one voxel layer of the bounds; the padding never emits any.
  const MeshOptions on_bounds{true};
  const LabeledMesh wider = mesh_whole_map(snap, on_bounds);
  IncrementalMesher mesher;
  mesher.set_options(on_bounds);
  expect_same_mesh(wider, mesher.update(snap), "bounds, frontier on bounds");
  EXPECT_GT(wider.size(), mesh.size());
  for (std::size_t t = 0; t < wider.size(); ++t) {
    for (std::uint32_t i : wider.triangles[t])
      EXPECT_TRUE(b.contains(wider.vertices_m[i].cast<double>(), c.voxel_size_m + 1e-6));
  }
}

// A room's wall lies on the bounds (x = 1 m). Its free side is known (carved here; in a run,
// rays grazing it toward the next wall of a corner) but no ray hit it: its unseen voxels lie in
// the layer just outside the bounds. With frontier_on_bounds it is frontier until a view
// measures it; without, it is neither frontier nor surface.
TEST(Mesh, UnmeasuredWallOnTheBoundsIsFrontierUntilAViewHitsIt) {
  const MapConfig c = bounds_ahead_config();
  TsdfMap map(c);
  FreeRegion inside;
  inside.boxes.push_back(c.bounds_m);
  map.carve_free(inside);
  const auto on_wall = [](const LabeledMesh& m, TriangleLabel label) {
    std::size_t n = 0;
    for (const TriangleInfo& t : m.info) {
      n += t.label == label && t.centroid_m.x() > 0.9 && std::abs(t.centroid_m.y()) < 0.2 &&
           std::abs(t.centroid_m.z()) < 0.2 && t.normal.x() < -0.9;
    }
    return n;
  };
  IncrementalMesher mesher;
  EXPECT_EQ(on_wall(mesher.update(map.snapshot()), TriangleLabel::kFrontier), 0u);
  mesher.set_options(MeshOptions{true});
  const LabeledMesh carved = mesher.update(map.snapshot());
  EXPECT_GT(on_wall(carved, TriangleLabel::kFrontier), 20u);
  EXPECT_EQ(on_wall(carved, TriangleLabel::kSurface), 0u);
  ASSERT_TRUE(
      map.integrate(
             render(small_camera(80, 60, 70.0), testing::pose_looking(Vec3::Zero(), Vec3::UnitX()),
                    [](const Vec3& o, const Vec3& d) { return testing::hit_plane(o, d, 0, 1.0); }))
          .ok());
  const MapSnapshot seen_snapshot = map.snapshot();
  const LabeledMesh seen = mesher.update(seen_snapshot);
  expect_same_mesh(mesh_whole_map(seen_snapshot, MeshOptions{true}), seen, "wall on the bounds");
  EXPECT_EQ(on_wall(seen, TriangleLabel::kFrontier), 0u);
  EXPECT_GT(on_wall(seen, TriangleLabel::kSurface), 20u);
}

// --- incremental == whole ----------------------------------------------------------------------

// With unmeasured surfaces as frontier, labels also read the face neighbours of a crossing's
// voxels (one block further), and the incremental mesher must still agree with the whole-map one.
class MeshIncremental : public ::testing::TestWithParam<bool> {};

TEST_P(MeshIncremental, EqualsWholeAfterRandomFrames) {
  const bool unmeasured = GetParam();
  MapConfig c;
  c.unmeasured_surfaces_are_frontier = unmeasured;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 1.8)};
  c.threads = 2;
  TsdfMap map(c);
  map.carve_free(FreeRegion::cube(Vec3(0.0, 0.0, 1.0), 0.4));
  const Vec3 room_lo(-0.95, -0.93, 0.02), room_hi(0.97, 0.91, 1.75);
  const Vec3 box_lo(0.2, -0.4, 0.02), box_hi(0.6, 0.1, 0.53);
  const auto scene = [&](const Vec3& o, const Vec3& d) {
    return std::min(testing::hit_box_inside(o, d, room_lo, room_hi),
                    testing::hit_box_outside(o, d, box_lo, box_hi));
  };
  const CameraIntrinsics K = small_camera(64, 48, 60.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  IncrementalMesher incremental(2);
  for (int frame = 0; frame < 12; ++frame) {
    const Vec3 eye(0.5 * u(rng), 0.5 * u(rng), 1.0 + 0.3 * u(rng));
    const Vec3 forward(u(rng), u(rng), 0.6 * u(rng));
    DepthFrame f = render(K, testing::pose_looking(eye, forward), scene, frame % 2 == 0);
    ASSERT_TRUE(map.integrate(f).ok());
    const MapSnapshot snap = map.snapshot();
    const LabeledMesh& inc = incremental.update(snap);
    expect_consistent(inc);
    if (frame > 0) {
      EXPECT_LT(incremental.last_stats().remeshed_pieces,
                map.block_count() * (unmeasured ? 27 : 8));
    }
    if (frame % 3 == 2 || frame == 11) {
      const std::string what = "frame " + std::to_string(frame);
      const LabeledMesh whole = mesh_whole_map(snap);
      expect_same_mesh(whole, inc, what);
      // A fresh mesher (one thread) gives the same mesh, and so does the whole-map mesher.
      IncrementalMesher fresh(1);
      const LabeledMesh& full = fresh.update(snap);
      expect_consistent(full);
      expect_same_mesh(whole, full, what + " (fresh)");
    }
  }
  const LabeledMesh& m = incremental.mesh();
  EXPECT_GT(m.count(TriangleLabel::kSurface), 500u);
  EXPECT_GT(m.count(TriangleLabel::kFrontier), 100u);
}
INSTANTIATE_TEST_SUITE_P(Mesh, MeshIncremental, ::testing::Bool());

// The vertical edge of a 4 cm leg whose two faces were measured (one view each) is surface, not
// unmeasured frontier, with unmeasured surfaces as frontier (the edge's crossings have their
// positive ends in front of the measured faces; the diagonal voxel off the edge, which no ray
// ends in, is on no crossing). SnapshotQueriesTest checks the same edge as a view target sees it.
TEST(Mesh, EdgeBetweenTwoMeasuredFacesIsNotUnmeasured) {
  TsdfMap map(testing::thin_object_config(testing::kLegSceneBounds, true));
  ASSERT_TRUE(testing::integrate_leg_seen_from_two_sides(map));
  const LabeledMesh mesh = mesh_whole_map(map.snapshot());
  // Triangles of the +x+y edge (between the two seen faces), in the middle third of the leg.
  std::size_t edge_frontier = 0, edge_surface = 0;
  for (const TriangleInfo& i : mesh.info) {
    const Eigen::Vector3f& p = i.centroid_m;
    if (p.z() < 0.25f || p.z() > 0.45f || p.x() < 0.0f || p.y() < 0.0f || p.x() > 0.05f ||
        p.y() > 0.05f || i.normal.x() < 0.3f || i.normal.y() < 0.3f) {
      continue;
    }
    ++(i.label == TriangleLabel::kFrontier ? edge_frontier : edge_surface);
  }
  EXPECT_GT(edge_surface, 5u);
  EXPECT_EQ(edge_frontier, 0u);
}

// The room's walls lie on the bounds (as in SIMENV1): the frontier cubes at the bounds are
// dropped, so pieces there reference vertices that their owner piece does not emit (orphans).
// Every frame is compared, and the sequence is long enough that the mesh also shrinks (frontier
// seen away), which moves triangles and vertices into the holes of removed pieces.
TEST(Mesh, IncrementalEqualsWholeEveryFrameWithWallsOnTheBounds) {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 1.6)};
  c.threads = 2;
  TsdfMap map(c);
  map.carve_free(FreeRegion::cube(Vec3(0.0, 0.0, 0.8), 0.4));
  const Vec3 box_lo(-0.5, 0.2, 0.0), box_hi(-0.1, 0.6, 0.45);
  const auto scene = [&](const Vec3& o, const Vec3& d) {
    return std::min(testing::hit_box_inside(o, d, c.bounds_m.min_m, c.bounds_m.max_m),
                    testing::hit_box_outside(o, d, box_lo, box_hi));
  };
  const CameraIntrinsics K = small_camera(48, 36, 70.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  IncrementalMesher incremental(2);
  std::size_t previous_triangles = 0, previous_vertices = 0;
  bool triangles_shrank = false, vertices_shrank = false;
  for (int frame = 0; frame < 16; ++frame) {
    const Vec3 eye(0.4 * u(rng), 0.4 * u(rng), 0.8 + 0.3 * u(rng));
    const Vec3 forward(u(rng), u(rng), 0.8 * u(rng));
    ASSERT_TRUE(
        map.integrate(render(K, testing::pose_looking(eye, forward), scene, frame % 2 == 1)).ok());
    const MapSnapshot snap = map.snapshot();
    const LabeledMesh& inc = incremental.update(snap);
    expect_consistent(inc);
    expect_same_mesh(mesh_whole_map(snap), inc, "frame " + std::to_string(frame));
    if (frame > 0) {
      triangles_shrank |= inc.size() < previous_triangles;
      vertices_shrank |= inc.vertices_m.size() < previous_vertices;
    }
    previous_triangles = inc.size();
    previous_vertices = inc.vertices_m.size();
  }
  EXPECT_TRUE(triangles_shrank);
  EXPECT_TRUE(vertices_shrank);
  EXPECT_GT(incremental.mesh().count(TriangleLabel::kSurface), 500u);
}

TEST(Mesh, IncrementalWithDirtyBitsEqualsWhole) {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -1.0, -1.0), Vec3(3.0, 1.5, 1.5)};
  TsdfMap map(c);
  IncrementalMesher mesher;
  const CameraIntrinsics K = small_camera(48, 36, 60.0);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(
        map.integrate(render(K, testing::pose_looking(Vec3(0, 0.2 * i, 0), Vec3(1, 0.3 * i, 0)),
                             [](const Vec3& o, const Vec3& d) {
                               return testing::hit_plane(o, d, 0, kWallX);
                             }))
            .ok());
    const std::vector<BlockIndex> dirty = map.take_dirty(MapConsumer::kMesh);
    const MapSnapshot snap = map.snapshot();
    const LabeledMesh& inc = mesher.update(snap, dirty);
    expect_consistent(inc);
    expect_same_mesh(mesh_whole_map(snap), inc, "frame " + std::to_string(i));
  }
}

// --- PLY -----------------------------------------------------------------------------------------

TEST(Mesh, PlyExportIsBinaryWithLabelsAndGreenFrontiers) {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -2.5, -2.5), Vec3(3.0, 2.5, 2.5)};
  TsdfMap map(c);
  ASSERT_TRUE(
      map
          .integrate(render(
              small_camera(40, 30, 50.0), testing::pose_looking(Vec3::Zero(), Vec3::UnitX()),
              [](const Vec3& o, const Vec3& d) { return testing::hit_plane(o, d, 0, kWallX); },
              true))
          .ok());
  const LabeledMesh mesh = IncrementalMesher().update(map.snapshot());
  const auto dir = std::filesystem::temp_directory_path() / "vantage_mesh_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "mesh.ply";
  write_ply(path, mesh);
  const std::string bytes = read_file(path);
  const std::string header_end = "end_header\n";
  const std::size_t h = bytes.find(header_end);
  ASSERT_NE(h, std::string::npos);
  const std::string header = bytes.substr(0, h);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("element vertex " + std::to_string(mesh.vertices_m.size())),
            std::string::npos);
  EXPECT_NE(header.find("element face " + std::to_string(mesh.size())), std::string::npos);
  EXPECT_NE(header.find("property uchar label"), std::string::npos);
  const std::size_t body = h + header_end.size();
  ASSERT_EQ(bytes.size(), body + mesh.vertices_m.size() * 15 + mesh.size() * 17);
  // Check the faces: indices, color by label.
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const char* f = bytes.data() + body + mesh.vertices_m.size() * 15 + t * 17;
    ASSERT_EQ(f[0], 3);
    std::int32_t idx;
    std::memcpy(&idx, f + 1, 4);
    ASSERT_EQ(static_cast<std::uint32_t>(idx), mesh.triangles[t][0]);
    const auto label = static_cast<std::uint8_t>(f[16]);
    ASSERT_EQ(label, static_cast<std::uint8_t>(mesh.info[t].label));
    if (mesh.info[t].label == TriangleLabel::kFrontier) {
      EXPECT_EQ(static_cast<std::uint8_t>(f[13]), 0);
      EXPECT_EQ(static_cast<std::uint8_t>(f[14]), 255);
    }
  }
  // No temporary file left.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vantage::mapping
