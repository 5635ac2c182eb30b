#include "vantage/sim/ground_truth.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "sim_test_util.hpp"

namespace vantage::sim {
namespace {

using testing::scene_path;

GroundTruthParams coarse() {
  GroundTruthParams p;
  p.samples_per_m2 = 2500;  // one per 4 cm^2: keeps the test fast
  p.voxel_size_m = 0.05;
  p.keep_all_samples = true;
  return p;
}

// Fraction of observable samples among those of `object` whose point satisfies `where`.
double observable_fraction(const GroundTruth& gt, int object,
                           const std::function<bool(const SurfaceSample&)>& where) {
  int n = 0, seen = 0;
  for (const SurfaceSample& s : gt.samples()) {
    if (s.object != object || !where(s)) continue;
    ++n;
    seen += s.observable;
  }
  EXPECT_GT(n, 0);
  return n ? static_cast<double>(seen) / n : 0.0;
}

TEST(GroundTruth, SamplesCoverEverySurfaceAtTheRequestedDensity) {
  const Scene s = load_scene(scene_path("simenv1.yaml"));
  GroundTruthParams p = coarse();
  p.compute_free_space = false;
  const GroundTruth gt(s, p);
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const double area = s.objects[i].mesh_W.total_area();
    int n = 0;
    for (const SurfaceSample& x : gt.samples()) n += x.object == static_cast<int>(i);
    EXPECT_NEAR(n, area * p.samples_per_m2, 1.0 + 0.001 * area * p.samples_per_m2)
        << s.objects[i].name;
  }
  // Deterministic.
  const GroundTruth again(s, p);
  ASSERT_EQ(again.samples().size(), gt.samples().size());
  for (std::size_t i = 0; i < gt.samples().size(); i += 97) {
    EXPECT_EQ(again.samples()[i].point_W, gt.samples()[i].point_W);
    EXPECT_EQ(again.samples()[i].observable, gt.samples()[i].observable);
  }
  // Room normals point into the room.
  for (const SurfaceSample& x : gt.samples()) {
    if (!s.objects[x.object].is_room()) continue;
    ASSERT_GT(x.normal_W.dot(s.bounds.center_m() - x.point_W), 0.0);
  }
}

TEST(GroundTruth, ObservabilityExcludesContactFacesAndKeepsOpenSurfaces) {
  const Scene s = load_scene(scene_path("simenv1.yaml"));
  GroundTruthParams p = coarse();
  p.compute_free_space = false;
  const GroundTruth gt(s, p);
  const int can = s.find("can"), top = s.find("table_yellow_top");
  const int floor = s.find("room_floor"), walls = s.find("room_walls");
  const Vec3 can_c = s.objects[can].T_W_O.translation();
  // The can's bottom rests on the table: never observable; its side and top are.
  EXPECT_EQ(
      observable_fraction(gt, can, [](const SurfaceSample& x) { return x.normal_W.z() < -0.9; }),
      0.0);
  EXPECT_EQ(
      observable_fraction(gt, can, [](const SurfaceSample& x) { return x.normal_W.z() > 0.9; }),
      1.0);
  EXPECT_GT(observable_fraction(
                gt, can, [](const SurfaceSample& x) { return std::abs(x.normal_W.z()) < 0.1; }),
            0.99);
  // The table top under the can is hidden; away from it the top is observable.
  EXPECT_EQ(observable_fraction(gt, top,
                                [&](const SurfaceSample& x) {
                                  return x.normal_W.z() > 0.9 &&
                                         (x.point_W - can_c).head<2>().norm() < 0.05;
                                }),
            0.0);
  EXPECT_GT(observable_fraction(gt, top,
                                [&](const SurfaceSample& x) {
                                  return x.normal_W.z() > 0.9 &&
                                         (x.point_W - can_c).head<2>().norm() > 0.08;
                                }),
            0.99);
  // Floor under a table leg: hidden. Walls: observable.
  const Vec3 leg = s.objects[s.find("table_yellow_leg1")].T_W_O.translation();
  EXPECT_EQ(observable_fraction(gt, floor,
                                [&](const SurfaceSample& x) {
                                  return (x.point_W - leg).head<2>().cwiseAbs().maxCoeff() < 0.015;
                                }),
            0.0);
  EXPECT_GT(observable_fraction(gt, walls, [](const SurfaceSample&) { return true; }), 0.99);
  EXPECT_GT(gt.observable_count(), 0.9 * gt.samples().size());
  EXPECT_LT(gt.observable_count(), gt.samples().size());
}

// Faces in contact with a solid much larger than the robot sphere: a camera position inside the
// cabinet would be clear of every triangle and see the face with nothing in between.
TEST(GroundTruth, FacesUnderALargeSolidAreNotObservable) {
  const Scene s = load_scene(scene_path("shelf_room.yaml"));
  GroundTruthParams p = coarse();
  p.compute_free_space = false;
  const GroundTruth gt(s, p);
  const SceneObject& cabinet = s.objects[s.find("cabinet")];
  const auto under_cabinet = [&](const SurfaceSample& x) {
    const Vec3 p(x.point_W.x(), x.point_W.y(), 0.5);  // its footprint, 1 cm in from the sides
    return cabinet.bounds_W.contains(p, -0.01);
  };
  EXPECT_EQ(observable_fraction(gt, s.find("room_floor"), under_cabinet), 0.0);
  EXPECT_EQ(observable_fraction(gt, s.find("pyramid"),
                                [](const SurfaceSample& x) { return x.normal_W.z() < -0.9; }),
            0.0);
  EXPECT_GT(observable_fraction(gt, s.find("pyramid"),
                                [](const SurfaceSample& x) { return x.normal_W.z() > 0.1; }),
            0.99);
}

TEST(GroundTruth, CoverageFollowsThePredicate) {
  const Scene s = load_scene(scene_path("simenv2.yaml"));
  GroundTruthParams p = coarse();
  p.compute_free_space = false;
  const GroundTruth gt(s, p);
  EXPECT_EQ(gt.surface_coverage([](const Vec3&, const Vec3&) { return true; }), 1.0);
  EXPECT_EQ(gt.surface_coverage([](const Vec3&, const Vec3&) { return false; }), 0.0);
  const double half =
      gt.surface_coverage([](const Vec3& p_W, const Vec3&) { return p_W.x() > 0.0; });
  EXPECT_GT(half, 0.4);
  EXPECT_LT(half, 0.6);
  std::size_t calls = 0;
  gt.surface_coverage([&](const Vec3&, const Vec3&) { return ++calls > 0; });
  EXPECT_EQ(calls, gt.observable_count());
}

// Slow reference for the free voxels: brute force over every triangle of the scene.
std::size_t reference_free_count(const Scene& s, double voxel, double clearance) {
  const TriangleMesh& m = s.triangles();
  std::size_t count = 0;
  const Vec3 n = (s.bounds.size_m() / voxel).array().floor();
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const Vec3 p = s.bounds.min_m + voxel * Vec3(i + 0.5, j + 0.5, k + 0.5);
        bool free = true;
        for (const SceneObject& o : s.objects) free = free && !o.contains(p, 0.0);
        for (std::size_t t = 0; free && t < m.triangles.size(); ++t) {
          // Distance to the triangle's plane bounds it from below; check exactly when close.
          const Vec3& a = m.vertices[m.triangles[t][0]];
          const Vec3& b = m.vertices[m.triangles[t][1]];
          const Vec3& c = m.vertices[m.triangles[t][2]];
          // Sample the triangle densely (it is a box face: flat) — exact enough at 1 mm.
          const Vec3 nrm = (b - a).cross(c - a).normalized();
          const double plane = std::abs((p - a).dot(nrm));
          if (plane > clearance + 1e-6) continue;
          const Vec3 q = p - (p - a).dot(nrm) * nrm;  // projection on the plane
          const double d0 = (b - a).cross(q - a).dot(nrm), d1 = (c - b).cross(q - b).dot(nrm),
                       d2 = (a - c).cross(q - c).dot(nrm);
          const bool in_tri = (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0);
          double dist = plane;
          if (!in_tri) {
            auto seg = [&](const Vec3& u, const Vec3& v) {
              const double t01 = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
              return (p - (u + t01 * (v - u))).norm();
            };
            dist = std::min({seg(a, b), seg(b, c), seg(c, a)});
          }
          if (dist <= clearance + 1e-6) free = false;
        }
        count += free;
      }
    }
  }
  return count;
}

TEST(GroundTruth, FreeSpaceMatchesABruteForceReference) {
  const Scene s = load_scene(scene_path("simenv0.yaml"));
  GroundTruthParams p = coarse();
  p.samples_per_m2 = 100;
  p.voxel_size_m = 0.1;
  const GroundTruth gt(s, p);
  const std::size_t reference = reference_free_count(s, 0.1, 0.05);
  EXPECT_NEAR(static_cast<double>(gt.free_voxel_count()), static_cast<double>(reference),
              0.002 * reference);
}

TEST(GroundTruth, FreeSpaceIsPlausibleAndCompletenessFollowsThePredicate) {
  const Scene s = load_scene(scene_path("simenv2.yaml"));
  GroundTruthParams p = coarse();
  const GroundTruth gt(s, p);
  const double v = p.voxel_size_m;
  // Room interior minus the layer of voxels touching the walls, minus the objects dilated by
  // the most a voxel grid can lose around them (a voxel and its clearance on every side).
  double objects = 0.0;
  for (const SceneObject& o : s.objects) {
    if (o.is_room()) continue;
    const Vec3 e = o.bounds_W.size_m().array() + 2.0 * v;
    objects += e.prod();
  }
  const double interior = std::pow(2.0 - 2.0 * v, 3);
  const double free_volume = gt.free_voxel_count() * v * v * v;
  EXPECT_LT(free_volume, interior);
  EXPECT_GT(free_volume, interior - objects);
  std::size_t visited = 0;
  gt.for_each_free_voxel([&](const Vec3& c) {
    ++visited;
    for (const SceneObject& o : s.objects) ASSERT_FALSE(o.contains(c)) << o.name;
  });
  EXPECT_EQ(visited, gt.free_voxel_count());
  EXPECT_EQ(gt.free_space_completeness([](const Vec3&) { return true; }), 1.0);
  EXPECT_EQ(gt.free_space_completeness([](const Vec3&) { return false; }), 0.0);
  const double low = gt.free_space_completeness([](const Vec3& c) { return c.z() < 1.0; });
  EXPECT_GT(low, 0.4);
  EXPECT_LT(low, 0.6);
}

TEST(GroundTruth, RejectsBadParameters) {
  const Scene s = load_scene(scene_path("simenv0.yaml"));
  GroundTruthParams p;
  p.voxel_size_m = 0.0;
  EXPECT_THROW(GroundTruth(s, p), std::invalid_argument);
  p = GroundTruthParams();
  p.samples_per_m2 = -1;
  EXPECT_THROW(GroundTruth(s, p), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::sim
