#include "vantage/common/ray_caster.hpp"

#include <gtest/gtest.h>

#include <random>

#include "vantage/common/mesh.hpp"

namespace vantage {
namespace {

TriangleMesh unit_box_at(const Vec3& center) {
  TriangleMesh m;
  Isometry3 T = Isometry3::Identity();
  T.translation() = center;
  m.append(make_box(Vec3(1, 1, 1)), T);
  return m;
}

TEST(RayCaster, EmptyCasterMissesEverything) {
  RayCaster caster;
  EXPECT_TRUE(caster.empty());
  EXPECT_FALSE(caster.intersect(Vec3::Zero(), Vec3::UnitX()).hit());
  EXPECT_FALSE(caster.occluded(Vec3::Zero(), Vec3::UnitX(), 0, 10));
  EXPECT_FALSE(caster.closest_point(Vec3::Zero(), 10).has_value());
}

TEST(RayCaster, IntersectOccludedAndNormals) {
  const RayCaster caster(unit_box_at(Vec3(3, 0, 0)));
  EXPECT_EQ(caster.triangle_count(), 12u);
  const RayHit hit = caster.intersect(Vec3::Zero(), Vec3::UnitX());
  ASSERT_TRUE(hit.hit());
  EXPECT_NEAR(hit.t, 2.5, 1e-6);
  EXPECT_NEAR(hit.normal.x(), -1.0, 1e-6);  // the box's -x face, outward
  EXPECT_FALSE(caster.intersect(Vec3::Zero(), Vec3::UnitX(), 0.0, 2.4).hit());
  EXPECT_TRUE(caster.occluded(Vec3::Zero(), Vec3::UnitX(), 0.0, 2.6));
  EXPECT_FALSE(caster.occluded(Vec3::Zero(), Vec3::UnitX(), 0.0, 2.4));
  EXPECT_FALSE(caster.occluded(Vec3::Zero(), -Vec3::UnitX(), 0.0, 100));
  // A non-unit direction: t is in units of |dir|.
  EXPECT_NEAR(caster.intersect(Vec3::Zero(), 2.0 * Vec3::UnitX()).t, 1.25, 1e-6);
}

TEST(RayCaster, ClosestPointAndSphereTest) {
  const RayCaster caster(unit_box_at(Vec3(3, 0, 0)));
  const auto cp = caster.closest_point(Vec3(1.0, 0.2, 0.1), 5.0);
  ASSERT_TRUE(cp.has_value());
  EXPECT_NEAR(cp->distance_m, 1.5, 1e-6);
  EXPECT_NEAR(cp->point.x(), 2.5, 1e-6);
  EXPECT_FALSE(caster.closest_point(Vec3(1.0, 0.2, 0.1), 1.4).has_value());
  // Nearest is the edge of the box for a point off the corner region.
  const auto edge = caster.closest_point(Vec3(2.0, 1.0, 0.0), 5.0);
  ASSERT_TRUE(edge);
  EXPECT_NEAR(edge->distance_m, std::sqrt(0.5), 1e-6);
  EXPECT_TRUE(caster.any_within(Vec3(2.45, 0, 0), 0.1));
  EXPECT_FALSE(caster.any_within(Vec3(2.35, 0, 0), 0.1));
  EXPECT_TRUE(caster.any_within(Vec3(3, 0, 0), 0.51));  // from inside, the faces are 0.5 away
  EXPECT_FALSE(caster.any_within(Vec3(3, 0, 0), 0.49));
}

TEST(RayCaster, PacketMatchesSingleRays) {
  TriangleMesh scene = unit_box_at(Vec3(3, 0, 0));
  scene.append(make_sphere(0.4), Isometry3(Eigen::Translation3d(0, 3, 0)));
  const RayCaster caster(scene);
  std::mt19937_64 rng(7);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int round = 0; round < 20; ++round) {
    RayPacket16 rays;
    HitPacket16 hits;
    for (int i = 0; i < 16; ++i) {
      rays.org_x[i] = rays.org_y[i] = rays.org_z[i] = 0.0f;
      Vec3f d(n(rng), n(rng), 0.3f * n(rng));
      d.normalize();
      rays.dir_x[i] = d.x();
      rays.dir_y[i] = d.y();
      rays.dir_z[i] = d.z();
      rays.t_min[i] = 0.0f;
      rays.t_max[i] = 100.0f;
      rays.valid[i] = (i % 5 == 4) ? 0 : -1;
    }
    caster.intersect16(rays, hits, /*coherent=*/false);
    for (int i = 0; i < 16; ++i) {
      const RayHit one = caster.intersect(
          Vec3::Zero(), Vec3(rays.dir_x[i], rays.dir_y[i], rays.dir_z[i]).cast<double>(), 0.0,
          100.0);
      if (!rays.valid[i]) {
        EXPECT_EQ(hits.primitive[i], kNoHit);
        continue;
      }
      EXPECT_EQ(hits.primitive[i], one.primitive);
      if (one.hit()) {
        EXPECT_NEAR(hits.t[i], one.t, 1e-5);
      }
    }
  }
}

TEST(RayCaster, UpdateVerticesMovesTheGeometryAndSetMeshReplacesIt) {
  TriangleMesh m = unit_box_at(Vec3(3, 0, 0));
  RayCaster caster(m);
  for (Vec3& v : m.vertices) v.x() += 1.0;
  caster.update_vertices(m.vertices);
  EXPECT_NEAR(caster.intersect(Vec3::Zero(), Vec3::UnitX()).t, 3.5, 1e-6);
  EXPECT_THROW(caster.update_vertices(std::vector<Vec3>(3)), std::invalid_argument);
  caster.set_mesh(make_sphere(1.0));
  EXPECT_NEAR(caster.intersect(Vec3(0, 0, 5), -Vec3::UnitZ()).t, 4.0, 1e-6);
  caster.set_mesh(TriangleMesh{});
  EXPECT_FALSE(caster.intersect(Vec3(0, 0, 5), -Vec3::UnitZ()).hit());
  TriangleMesh bad;
  bad.vertices = {Vec3::Zero()};
  bad.triangles = {Triangle(0, 0, 1)};
  EXPECT_THROW(caster.set_mesh(bad), std::invalid_argument);
}

TEST(RayCaster, RenderGivesPrimitiveIdsAndZDepth) {
  // A wall at x = 2 facing the camera (optical z along world +x).
  TriangleMesh wall;
  wall.vertices = {Vec3(2, -5, -5), Vec3(2, 5, -5), Vec3(2, 5, 5), Vec3(2, -5, 5)};
  wall.triangles = {Triangle(0, 2, 1), Triangle(0, 3, 2)};
  const RayCaster caster(wall);
  CameraIntrinsics K = CameraIntrinsics().scaled(0.25);
  const Isometry3 T_W_C = optical_from_body(Isometry3::Identity());
  ImageHits hits;
  caster.render(T_W_C, K, 10.0, hits);
  ASSERT_EQ(hits.z_m.size(), K.pixel_count());
  std::size_t seen[2] = {0, 0};
  for (std::size_t i = 0; i < hits.z_m.size(); ++i) {
    ASSERT_NE(hits.primitive[i], kNoHit);
    EXPECT_NEAR(hits.z_m[i], 2.0, 1e-5);
    ++seen[hits.primitive[i]];
  }
  EXPECT_GT(seen[0], 0u);
  EXPECT_GT(seen[1], 0u);
  caster.render(T_W_C, K, 1.5, hits, /*parallel=*/false);  // wall beyond max_z
  for (std::size_t i = 0; i < hits.z_m.size(); ++i) EXPECT_EQ(hits.primitive[i], kNoHit);
}

}  // namespace
}  // namespace vantage
