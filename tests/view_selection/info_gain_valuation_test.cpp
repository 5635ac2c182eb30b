#include "vantage/view_selection/info_gain_valuation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "analytic_map.hpp"
#include "small_world.hpp"
#include "valuation_test_util.hpp"
#include "vantage/robot/free_flyer.hpp"

namespace vantage::view_selection {
namespace {

using mapping::TriangleLabel;
using testing::camera_at;

// An axis-aligned square facing -x (normal toward the origin side) at x = x_m, centred on
// (x_m, y_m, z_m), appended to `mesh` with one label.
void add_square(mapping::LabeledMesh& mesh, double x_m, double y_m, double z_m, double half_m,
                TriangleLabel label) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices_m.size());
  for (const auto& [dy, dz] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    mesh.vertices_m.emplace_back(x_m, y_m + dy * half_m, z_m + dz * half_m);
    mesh.vertex_colors.push_back({0, 255, 0});
  }
  for (const std::array<std::uint32_t, 3>& t : {std::array<std::uint32_t, 3>{0, 2, 1}, {0, 3, 2}}) {
    mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    mapping::TriangleInfo info;
    info.normal = Eigen::Vector3f(x_m > 0 ? -1.0f : 1.0f, 0.0f, 0.0f);
    info.label = label;
    mesh.info.push_back(info);
  }
}

class InfoGainValuationTest : public ::testing::Test {
 protected:
  InfoGainValuationTest() {
    map.known = Aabb{Vec3(-3, -3, -1), Vec3(3, 3, 3)};
    add_square(mesh, 1.5, 0.0, 1.0, 1.0, TriangleLabel::kFrontier);
    add_square(mesh, -1.5, 0.0, 1.0, 1.0, TriangleLabel::kSurface);
  }
  ValuationInput input(const std::vector<Isometry3>& poses) {
    return case_.input(map, poses, here, robot, &mesh, &start);
  }
  std::vector<double> evaluate(InfoGainValuation& v, const ValuationInput& in) {
    std::vector<double> values(in.targets.size(), -1.0);
    v.evaluate(in, values);
    return values;
  }

  CameraIntrinsics camera;  // Kinect-like: 640 x 480, 0.5-4 m
  testing::AnalyticMap map;
  robot::FreeFlyer robot{{Aabb{Vec3(-3, -3, -1), Vec3(3, 3, 3)}, 0.1}};
  Isometry3 here = camera_at(Vec3(0, 0, 1), Vec3::UnitX());
  robot::Configuration start = robot::FreeFlyer::configuration_from_pose(body_from_optical(here));
  mapping::LabeledMesh mesh;
  testing::OnePosePerTarget case_;
};

TEST_F(InfoGainValuationTest, AViewOfTheFrontierScoresHigherThanOneFacingAway) {
  InfoGainValuation v(camera);
  const auto values = evaluate(v, input({camera_at(Vec3(0, 0, 1), Vec3::UnitX()),
                                         camera_at(Vec3(0, 0, 1), -Vec3::UnitX())}));
  EXPECT_DOUBLE_EQ(values[0], 1.0);  // the best view normalizes
  EXPECT_DOUBLE_EQ(values[1], 0.0);  // sees only surface
  EXPECT_EQ(v.stats().last_candidates_scored, 2u);
}

TEST_F(InfoGainValuationTest, CountsFrontierPixelsInsideTheRangeOnly) {
  InfoGainValuation v(camera);
  (void)evaluate(v, input({here}));
  // 2 x 2 m square at 1.5 m fills the whole 58 x 45 degree view.
  EXPECT_EQ(v.frontier_pixels(here), 160 * 120);
  // Beyond the range nothing is measured; closer than the minimum range neither.
  camera.max_range_m = 1.2;
  InfoGainValuation short_range(camera);
  (void)evaluate(short_range, input({here}));
  EXPECT_EQ(short_range.frontier_pixels(here), 0);
  camera.max_range_m = 4.0;
  camera.min_range_m = 1.6;
  InfoGainValuation far_only(camera);
  (void)evaluate(far_only, input({here}));
  EXPECT_EQ(far_only.frontier_pixels(here), 0);
}

TEST_F(InfoGainValuationTest, ASurfaceInFrontHidesTheFrontierBehindIt) {
  InfoGainValuation open(camera);
  (void)evaluate(open, input({here}));
  const std::int64_t all = open.frontier_pixels(here);
  add_square(mesh, 1.0, 0.0, 1.0, 0.2, TriangleLabel::kSurface);  // a box face in front
  InfoGainValuation hidden(camera);
  (void)evaluate(hidden, input({here}));
  const std::int64_t some = hidden.frontier_pixels(here);
  EXPECT_GT(some, 0);
  EXPECT_LT(some, all);
  // The occluder covers 0.4 x 0.4 m at 1 m: about (0.4 * 131.25)^2 pixels of the 160 x 120.
  EXPECT_NEAR(static_cast<double>(all - some), 0.16 * 131.25 * 131.25, 0.1 * 0.16 * 17226.6);
}

TEST_F(InfoGainValuationTest, ARenderStopsOnlyWhenItCannotExceedTheBound) {
  InfoGainValuation v(camera);
  (void)evaluate(v, input({here}));
  const std::uint64_t before = v.rays();
  EXPECT_LE(v.frontier_pixels(camera_at(Vec3(0, 0, 1), -Vec3::UnitX()), 160 * 120 / 2),
            160 * 120 / 2);
  EXPECT_LT(v.rays() - before, 160u * 120u);                     // stopped early
  EXPECT_EQ(v.frontier_pixels(here, 160 * 120 - 1), 160 * 120);  // exact when it exceeds
}

TEST_F(InfoGainValuationTest, InfeasibleCandidatesAreNotRenderedUnlessAsked) {
  // The second pose lies outside the known space (collision: unseen counts as occupied).
  const std::vector<Isometry3> poses = {here, camera_at(Vec3(2.5, 0, 1), -Vec3::UnitX())};
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(1.4, 2, 2)};
  InfoGainValuation v(camera);
  const auto values = evaluate(v, input(poses));
  EXPECT_EQ(v.stats().last_candidates_scored, 1u);
  EXPECT_DOUBLE_EQ(values[1], 0.0);
  InfoGainOptions every;
  every.feasible_only = false;
  InfoGainValuation all(camera, every);
  (void)evaluate(all, input(poses));
  EXPECT_EQ(all.stats().last_candidates_scored, 2u);
}

TEST_F(InfoGainValuationTest, TheSceneIsRebuiltOnlyWhenTheMeshChanges) {
  InfoGainValuation v(camera);
  (void)evaluate(v, input({here}));
  (void)evaluate(v, input({here}));
  EXPECT_EQ(v.scene_builds(), 1u);
  mesh.vertices_m[0].x() += 0.01f;
  (void)evaluate(v, input({here}));
  EXPECT_EQ(v.scene_builds(), 2u);
  // A label alone changes the count without a rebuild.
  for (auto& info : mesh.info) info.label = TriangleLabel::kSurface;
  EXPECT_EQ(evaluate(v, input({here}))[0], 0.0);
  EXPECT_EQ(v.scene_builds(), 2u);
}

TEST_F(InfoGainValuationTest, NeedsTheMesh) {
  InfoGainValuation v(camera);
  ValuationInput in = input({here});
  in.mesh = nullptr;
  std::vector<double> values(1);
  EXPECT_THROW(v.evaluate(in, values), std::invalid_argument);
  EXPECT_THROW(InfoGainValuation(camera, InfoGainOptions{0, 120, true, 0}), std::invalid_argument);
}

// A square of side 2 * half_m centred on c with unit normal n, appended to `mesh` with one label.
void add_oriented_square(mapping::LabeledMesh& mesh, const Vec3& c, const Vec3& n, double half_m,
                         TriangleLabel label) {
  const Vec3 helper = std::abs(n.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 a = n.cross(helper).normalized() * half_m, b = n.cross(a).normalized() * half_m;
  const auto base = static_cast<std::uint32_t>(mesh.vertices_m.size());
  for (const Vec3& v : {Vec3(c - a - b), Vec3(c + a - b), Vec3(c + a + b), Vec3(c - a + b)}) {
    mesh.vertices_m.push_back(v.cast<float>());
    mesh.vertex_colors.push_back({0, 255, 0});
  }
  for (const std::array<std::uint32_t, 3>& t : {std::array<std::uint32_t, 3>{0, 1, 2}, {0, 2, 3}}) {
    mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    mapping::TriangleInfo info;
    info.normal = n.cast<float>();
    info.label = label;
    mesh.info.push_back(info);
  }
}

// Rays are cast only where a frontier sphere projects: the count must equal one ray per pixel,
// including from poses inside the cloud of frontier (spheres reaching the camera plane), pixels
// at the edge of a sphere's projection, and frontier closer than the minimum range.
TEST_F(InfoGainValuationTest, CullingToFrontierSpheresChangesNoCount) {
  mesh = {};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.2, 3.0), uy(-1.5, 1.5), uz(0.0, 2.0), un(-1.0, 1.0);
  const auto random_normal = [&] {
    Vec3 n(un(rng), un(rng), un(rng));
    return n.norm() > 1e-3 ? Vec3(n.normalized()) : Vec3(Vec3::UnitX());
  };
  for (int i = 0; i < 300; ++i) {
    add_oriented_square(mesh, Vec3(ux(rng), uy(rng), uz(rng)), random_normal(), 0.03,
                        TriangleLabel::kFrontier);
  }
  for (int i = 0; i < 40; ++i) {
    add_oriented_square(mesh, Vec3(ux(rng), uy(rng), uz(rng)), random_normal(), 0.15,
                        TriangleLabel::kSurface);
  }
  InfoGainValuation v(camera);
  (void)evaluate(v, input({here}));  // brings the scene up to the mesh
  std::vector<Vec3> vertices;
  for (const auto& x : mesh.vertices_m) vertices.push_back(x.cast<double>());
  std::vector<Triangle> triangles;
  for (const auto& t : mesh.triangles)
    triangles.emplace_back(static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2]));
  const RayCaster reference(vertices, triangles);
  const CameraIntrinsics& K = v.render_camera();
  std::int64_t total = 0;
  for (int i = 0; i < 25; ++i) {
    const Isometry3 T_W_C = camera_at(Vec3(ux(rng) - 0.5, uy(rng), uz(rng)), random_normal());
    const Eigen::Matrix3f R = T_W_C.linear().cast<float>();
    const Vec3 o = T_W_C.translation().cast<float>().cast<double>();
    std::int64_t expected = 0;
    for (int y = 0; y < K.height_px; ++y)
      for (int x = 0; x < K.width_px; ++x) {
        const Eigen::Vector3f d_C((static_cast<float>(x) - static_cast<float>(K.cx_px)) *
                                      static_cast<float>(1.0 / K.fx_px),
                                  (static_cast<float>(y) - static_cast<float>(K.cy_px)) *
                                      static_cast<float>(1.0 / K.fy_px),
                                  1.0f);
        const RayHit hit = reference.intersect(o, (R * d_C).cast<double>(), 0.0, K.max_range_m);
        expected += hit.hit() && mesh.info[hit.primitive].label == TriangleLabel::kFrontier &&
                    hit.t >= static_cast<float>(K.min_range_m);
      }
    const std::int64_t n = v.frontier_pixels(T_W_C);
    // Packets and single rays may disagree on a ray through a shared edge; culling would lose
    // whole tiles.
    EXPECT_NEAR(static_cast<double>(n), static_cast<double>(expected), 2.0 + 0.002 * expected)
        << "pose " << i;
    total += expected;
  }
  EXPECT_GT(total, 25 * 100);  // the poses see frontier
}

// Reference counts: for each target in `targets`, the largest N over its feasible candidates by
// full renders (0 for the other targets), and their maximum.
std::vector<std::int64_t> reference_best(const InfoGainValuation& v, const testing::SmallWorld& w,
                                         std::span<const std::uint32_t> targets,
                                         std::int64_t& max_n, std::size_t& rendered) {
  const std::vector<std::uint8_t> feasible = testing::feasibility(w.input());
  std::vector<std::int64_t> best(w.targets.size(), 0);
  max_n = 0;
  rendered = 0;
  for (const std::uint32_t t : targets) {
    for (std::uint32_t c = w.candidate_begin[t]; c < w.candidate_begin[t + 1]; ++c) {
      if (!feasible[c]) continue;
      ++rendered;
      best[t] = std::max(best[t], v.frontier_pixels(w.candidates[c].T_W_C));
    }
    max_n = std::max(max_n, best[t]);
  }
  return best;
}

// The slow reference: every feasible candidate rendered in full, eq. 2 as written.
TEST(InfoGainValuationReferenceTest, EarlyStoppedRendersGiveTheExactValues) {
  const testing::SmallWorld& w = testing::small_world();
  InfoGainOptions every;
  every.max_renders = 0;
  InfoGainValuation v(w.camera, every);
  std::vector<double> fast(w.targets.size());
  v.evaluate(w.input(), fast);
  std::vector<std::uint32_t> all(w.targets.size());
  std::iota(all.begin(), all.end(), 0u);
  std::int64_t max_n = 0;
  std::size_t rendered = 0;
  const std::vector<std::int64_t> best = reference_best(v, w, all, max_n, rendered);
  ASSERT_GT(max_n, 0);
  for (std::size_t t = 0; t < w.targets.size(); ++t) {
    EXPECT_EQ(fast[t], static_cast<double>(best[t]) / max_n) << "target " << t;
  }
  EXPECT_EQ(v.stats().last_candidates_scored, rendered);
  EXPECT_LT(rendered, w.candidates.size());  // some fail the filters
}

TEST(InfoGainValuationReferenceTest, ABudgetScoresTheNearestTargetsWhole) {
  const testing::SmallWorld& w = testing::small_world();
  InfoGainOptions budget;
  budget.max_renders = 100;
  InfoGainValuation v(w.camera, budget);
  std::vector<double> values(w.targets.size());
  v.evaluate(w.input(), values);
  // The reference: targets by increasing pose distance of their nearest candidate, taken whole
  // while fewer than 100 feasible candidates were taken.
  std::vector<double> nearest(w.targets.size(), 1e300);
  for (std::size_t t = 0; t < w.targets.size(); ++t) {
    for (std::uint32_t c = w.candidate_begin[t]; c < w.candidate_begin[t + 1]; ++c) {
      nearest[t] = std::min(nearest[t], pose_distance_me(w.T_W_C_start, w.candidates[c].T_W_C));
    }
  }
  std::vector<std::uint32_t> order;
  order_targets(w.input(), nearest, order);
  const std::vector<std::uint8_t> feasible = testing::feasibility(w.input());
  std::size_t taken = 0, flagged = 0;
  for (const std::uint32_t t : order) {
    if (flagged >= 100) break;
    ++taken;
    for (std::uint32_t c = w.candidate_begin[t]; c < w.candidate_begin[t + 1]; ++c) {
      flagged += feasible[c];
    }
  }
  std::int64_t max_n = 0;
  std::size_t rendered = 0;
  const std::vector<std::int64_t> best =
      reference_best(v, w, std::span(order).first(taken), max_n, rendered);
  ASSERT_GT(max_n, 0);
  EXPECT_LT(taken, w.targets.size());
  EXPECT_EQ(v.stats().last_candidates_scored, rendered);
  EXPECT_EQ(rendered, flagged);
  EXPECT_GE(flagged, 100u);
  for (std::size_t t = 0; t < w.targets.size(); ++t) {
    EXPECT_EQ(values[t], static_cast<double>(best[t]) / max_n) << "target " << t;
  }
  // Nearer targets were scored: the values of the first taken ones are not all zero.
  EXPECT_GT(*std::max_element(values.begin(), values.end()), 0.0);
}

}  // namespace
}  // namespace vantage::view_selection
