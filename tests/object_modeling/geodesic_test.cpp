#include "vantage/object_modeling/geodesic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace vantage::object_modeling {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Appends another mesh (disjoint: its own vertices).
void append(Mesh& to, const Mesh& from) {
  const auto offset = static_cast<std::uint32_t>(to.vertices.size());
  to.vertices.insert(to.vertices.end(), from.vertices.begin(), from.vertices.end());
  for (const auto& t : from.triangles)
    to.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

// An nx x ny vertex grid in the plane z = 0 with the given spacing (m), origin at (0, 0). Each
// quad is split along a diagonal: alternating (a "union jack" pattern) unless `random_diagonals`
// (seeded), and vertices are moved in the plane by up to `jitter` * spacing when jitter > 0.
Mesh grid(int nx, int ny, double spacing_m, bool random_diagonals = false, double jitter = 0.0,
          unsigned seed = 7) {
  Mesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double x = i * spacing_m, y = j * spacing_m;
      if (jitter > 0.0 && i > 0 && j > 0 && i < nx - 1 && j < ny - 1) {
        x += jitter * spacing_m * unit(rng);
        y += jitter * spacing_m * unit(rng);
      }
      m.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
    }
  std::bernoulli_distribution coin(0.5);
  const auto id = [nx](int i, int j) { return static_cast<std::uint32_t>(j * nx + i); };
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const bool main_diagonal = random_diagonals ? coin(rng) : (i + j) % 2 == 0;
      if (main_diagonal) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  return m;
}

// Icosphere: an icosahedron subdivided `levels` times, vertices projected on the sphere.
Mesh icosphere(int levels, double radius_m) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                                    {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                                    {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  for (auto& x : v) x.normalize();
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    const auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return midpoint[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (const auto& t : f) {
      const std::uint32_t a = mid(t[0], t[1]), b = mid(t[1], t[2]), c = mid(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  Mesh m;
  for (const auto& x : v) m.vertices.push_back((radius_m * x).cast<float>());
  m.triangles = f;
  return m;
}

// The closed surface of a box [0, size] with square cells of about `cell_m`, shared vertices
// along the edges (merged by position).
Mesh box_surface(const Eigen::Vector3d& size_m, double cell_m) {
  Mesh m;
  std::map<std::tuple<long, long, long>, std::uint32_t> index;
  const auto vertex = [&](const Eigen::Vector3d& p) {
    const auto key = std::make_tuple(std::lround(p.x() * 1e6), std::lround(p.y() * 1e6),
                                     std::lround(p.z() * 1e6));
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    m.vertices.push_back(p.cast<float>());
    return index[key] = static_cast<std::uint32_t>(m.vertices.size() - 1);
  };
  // Each face: fixed axis `a` at value 0 or size; the other two axes gridded.
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const int u = (a + 1) % 3, w = (a + 2) % 3;
      const int nu = std::max(1, static_cast<int>(std::lround(size_m[u] / cell_m)));
      const int nw = std::max(1, static_cast<int>(std::lround(size_m[w] / cell_m)));
      const auto at = [&](int i, int j) {
        Eigen::Vector3d p;
        p[a] = side * size_m[a];
        p[u] = size_m[u] * i / nu;
        p[w] = size_m[w] * j / nw;
        return vertex(p);
      };
      for (int j = 0; j < nw; ++j)
        for (int i = 0; i < nu; ++i) {
          const std::uint32_t p0 = at(i, j), p1 = at(i + 1, j), p2 = at(i + 1, j + 1),
                              p3 = at(i, j + 1);
          if ((i + j) % 2 == 0) {
            m.triangles.push_back({p0, p1, p2});
            m.triangles.push_back({p0, p2, p3});
          } else {
            m.triangles.push_back({p0, p1, p3});
            m.triangles.push_back({p1, p2, p3});
          }
        }
    }
  return m;
}

// The triangle whose centroid is nearest to p.
std::uint32_t triangle_nearest(const Mesh& m, const Eigen::Vector3d& p) {
  std::uint32_t best = 0;
  double best_d = kInf;
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::uint32_t v : m.triangles[t]) c += m.vertices[v].cast<double>() / 3.0;
    if ((c - p).norm() < best_d) {
      best_d = (c - p).norm();
      best = t;
    }
  }
  return best;
}

std::vector<Eigen::Vector3d> source_points(const Mesh& m, const std::vector<std::uint32_t>& src) {
  std::vector<Eigen::Vector3d> out;
  for (std::uint32_t t : src)
    for (std::uint32_t v : m.triangles[t]) out.push_back(m.vertices[v].cast<double>());
  return out;
}

// Exact distance per vertex from a per-point metric to the nearest source vertex.
std::vector<double> exact(
    const Mesh& m, const std::vector<std::uint32_t>& src,
    const std::function<double(const Eigen::Vector3d&, const Eigen::Vector3d&)>& metric) {
  const std::vector<Eigen::Vector3d> s = source_points(m, src);
  std::vector<double> d(m.vertices.size(), kInf);
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    for (const auto& q : s) d[v] = std::min(d[v], metric(m.vertices[v].cast<double>(), q));
  return d;
}

double euclidean(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm();
}

// Mean of |d - exact| / exact over the vertices where `use` holds and exact > 0.
double mean_relative_error(const std::vector<double>& d, const std::vector<double>& truth,
                           const std::function<bool(std::size_t)>& use = {}) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t v = 0; v < d.size(); ++v) {
    if (!(truth[v] > 0.0) || !std::isfinite(truth[v]) || (use && !use(v))) continue;
    sum += std::abs(d[v] - truth[v]) / truth[v];
    ++n;
  }
  EXPECT_GT(n, 0u);
  return n ? sum / n : kInf;
}

TEST(HeatGeodesics, PlaneGridWithinThreePercentOfEuclidean) {
  const Mesh m = grid(50, 50, 0.02);
  const std::vector<std::uint32_t> src = {triangle_nearest(m, {0.49, 0.49, 0.0})};
  HeatGeodesics heat;
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  ASSERT_EQ(d.vertex_m.size(), m.vertices.size());
  ASSERT_EQ(d.triangle_m.size(), m.triangles.size());
  const std::vector<double> truth = exact(m, src, euclidean);
  const double err = mean_relative_error(d.vertex_m, truth);
  EXPECT_LE(err, 0.03);
  // The far corner, 0.68 m away: the Neumann boundary (the heat cannot leave the mesh) bends
  // the distances a little near the rim (Crane et al. 2013 discuss boundary conditions).
  EXPECT_NEAR(d.vertex_m[0], truth[0], 0.05 * truth[0]);
  EXPECT_EQ(heat.last_stats().components, 1u);
  EXPECT_EQ(heat.last_stats().solved_vertices, m.vertices.size());
  for (std::uint32_t v : m.triangles[src[0]]) EXPECT_EQ(d.vertex_m[v], 0.0);
}

TEST(HeatGeodesics, SourceRegionIsAtDistanceZeroAndDistancesStartAtItsRim) {
  // A disk of source triangles, 10 cm in radius, as a likely-changed object's surface: the
  // distance outside is the distance to the disk's nearest vertex, not to its centre.
  const Mesh m = grid(50, 50, 0.02, /*random_diagonals=*/true, /*jitter=*/0.3);
  std::vector<std::uint32_t> src;
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::uint32_t v : m.triangles[t]) c += m.vertices[v].cast<double>() / 3.0;
    if ((c - Eigen::Vector3d(0.49, 0.49, 0.0)).norm() < 0.1) src.push_back(t);
  }
  ASSERT_GT(src.size(), 100u);
  HeatGeodesics heat;
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  const std::vector<double> truth = exact(m, src, euclidean);
  EXPECT_LE(mean_relative_error(d.vertex_m, truth), 0.03);
  // Just outside the rim (within 6 cm): no bias (phi shifted to 0 at the region's minimum would
  // be about the radius too long), a few mm of error, under a centimetre everywhere.
  double bias = 0.0, sum = 0.0;
  std::size_t n = 0;
  for (std::size_t v = 0; v < truth.size(); ++v) {
    if (truth[v] == 0.0) {
      EXPECT_EQ(d.vertex_m[v], 0.0) << v;
    } else if (truth[v] < 0.06) {
      EXPECT_NEAR(d.vertex_m[v], truth[v], 0.01) << v;
      bias += d.vertex_m[v] - truth[v];
      sum += std::abs(d.vertex_m[v] - truth[v]);
      ++n;
    }
  }
  ASSERT_GT(n, 50u);
  EXPECT_LE(std::abs(bias / n), 0.002);
  EXPECT_LE(sum / n, 0.003);
}

TEST(HeatGeodesics, SphereWithinThreePercentOfGreatCircle) {
  constexpr double kRadius = 0.5;
  const Mesh m = icosphere(5, kRadius);  // 10242 vertices, edges about 1.9 cm
  const std::vector<std::uint32_t> src = {triangle_nearest(m, {0.0, 0.0, kRadius})};
  HeatGeodesics heat;
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  const std::vector<double> truth =
      exact(m, src, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        return kRadius * std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
      });
  EXPECT_LE(mean_relative_error(d.vertex_m, truth), 0.03);
  // The antipode is pi R away.
  const std::uint32_t south = triangle_nearest(m, {0.0, 0.0, -kRadius});
  EXPECT_NEAR(d.vertex_m[m.triangles[south][0]], M_PI * kRadius, 0.03 * M_PI * kRadius);
}

TEST(HeatGeodesics, TableTopWithinThreePercentOnTheTopFace) {
  // A 0.9 x 0.6 x 0.04 m table top (SIMENV2's yellow one) at 2 cm; the source near the top's
  // centre. On the (convex, flat) top face the geodesic is the straight line.
  const Eigen::Vector3d size(0.9, 0.6, 0.04);
  const Mesh m = box_surface(size, 0.02);
  const std::vector<std::uint32_t> src = {triangle_nearest(m, {0.45, 0.3, 0.04})};
  HeatGeodesics heat;
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  const std::vector<double> truth = exact(m, src, euclidean);
  const auto on_top = [&](std::size_t v) { return m.vertices[v].z() > 0.04f - 1e-6f; };
  EXPECT_LE(mean_relative_error(d.vertex_m, truth, on_top), 0.03);
  // Everywhere: finite, and not shorter than the straight line by more than the method's
  // pointwise error (a few % along the grid's axes through the source, on a grid this regular).
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    ASSERT_TRUE(std::isfinite(d.vertex_m[v])) << v;
    EXPECT_GE(d.vertex_m[v], 0.95 * truth[v] - 0.005) << v;
  }
}

TEST(HeatGeodesics, ComponentWithoutSourcesIsInfinite) {
  Mesh m = grid(20, 20, 0.02);
  Mesh other = grid(20, 20, 0.02);
  for (auto& v : other.vertices) v.z() += 0.5f;
  const auto first_other_vertex = m.vertices.size();
  const auto first_other_triangle = m.triangles.size();
  append(m, other);
  const std::vector<std::uint32_t> src = {0};
  HeatGeodesics heat;
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  EXPECT_EQ(heat.last_stats().components, 1u);
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (v < first_other_vertex) {
      EXPECT_TRUE(std::isfinite(d.vertex_m[v])) << v;
    } else {
      EXPECT_EQ(d.vertex_m[v], kInf) << v;
    }
  }
  for (std::size_t t = first_other_triangle; t < m.triangles.size(); ++t)
    EXPECT_EQ(d.triangle_m[t], kInf) << t;
}

TEST(HeatGeodesics, NoSourcesGivesInfinityEverywhere) {
  const Mesh m = grid(10, 10, 0.02);
  HeatGeodesics heat;
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, {});
  for (double x : d.vertex_m) EXPECT_EQ(x, kInf);
  for (double x : d.triangle_m) EXPECT_EQ(x, kInf);
  EXPECT_EQ(heat.last_stats().components, 0u);
}

TEST(HeatGeodesics, TriangleDistanceIsTheMeanOfItsVertices) {
  const Mesh m = grid(20, 20, 0.02);
  HeatGeodesics heat;
  const std::vector<std::uint32_t> src = {5};
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    EXPECT_DOUBLE_EQ(d.triangle_m[t],
                     (d.vertex_m[tri[0]] + d.vertex_m[tri[1]] + d.vertex_m[tri[2]]) / 3.0);
  }
  EXPECT_EQ(d.triangle_m[5], 0.0);
}

TEST(HeatGeodesics, MaxDistanceMatchesTheUnrestrictedSolveBelowTheCap) {
  constexpr double kRadius = 0.5, kCap = 0.3;
  const Mesh m = icosphere(5, kRadius);
  const std::vector<std::uint32_t> src = {triangle_nearest(m, {kRadius, 0.0, 0.0}),
                                          triangle_nearest(m, {0.0, kRadius, 0.0})};
  const std::vector<double> truth =
      exact(m, src, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        return kRadius * std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
      });
  HeatGeodesics full;
  const std::vector<double> unrestricted = full.compute(m.vertices, m.triangles, src).vertex_m;
  HeatGeodesicsConfig config;
  config.max_distance_m = kCap;
  HeatGeodesics capped(config);
  const GeodesicDistances& d = capped.compute(m.vertices, m.triangles, src);
  EXPECT_LT(capped.last_stats().solved_vertices, m.vertices.size() / 2);
  // Below the cap: the same distances up to the heat method's own error (the cut moves the
  // Neumann boundary, and the Poisson solve is global), and as close to the exact ones.
  std::size_t compared = 0;
  double sum_difference = 0.0;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (unrestricted[v] < kCap - 0.01) {
      ASSERT_TRUE(std::isfinite(d.vertex_m[v])) << v;
      EXPECT_NEAR(d.vertex_m[v], unrestricted[v], 0.01) << v;
      sum_difference += std::abs(d.vertex_m[v] - unrestricted[v]);
      ++compared;
    } else if (unrestricted[v] > kCap + 0.01) {
      EXPECT_EQ(d.vertex_m[v], kInf) << v;
    }
    if (std::isfinite(d.vertex_m[v])) {
      EXPECT_LE(d.vertex_m[v], kCap);
    }
  }
  ASSERT_GT(compared, 100u);
  EXPECT_LE(sum_difference / compared, 0.002);
  const auto below_cap = [&](std::size_t v) { return unrestricted[v] < kCap - 0.01; };
  EXPECT_LE(mean_relative_error(d.vertex_m, truth, below_cap),
            mean_relative_error(unrestricted, truth, below_cap) + 0.005);
}

TEST(HeatGeodesics, SecondCallOnTheSameMeshReusesTheFactorizations) {
  const Mesh m = icosphere(4, 0.5);
  const std::vector<std::uint32_t> src = {17};
  HeatGeodesics heat;
  const std::vector<double> first = heat.compute(m.vertices, m.triangles, src).vertex_m;
  EXPECT_EQ(heat.last_stats().symbolic_analyses, 1u);
  EXPECT_EQ(heat.last_stats().numeric_factorizations, 2u);
  const std::vector<double> second = heat.compute(m.vertices, m.triangles, src).vertex_m;
  EXPECT_EQ(heat.last_stats().symbolic_analyses, 0u);
  EXPECT_EQ(heat.last_stats().numeric_factorizations, 0u);
  EXPECT_EQ(heat.last_stats().reused_factorizations, 2u);
  EXPECT_EQ(first, second);  // bit for bit
  // Other sources on the same mesh: the same heat factor and analysis; the Poisson matrix pins
  // the sources, so it is refactorized.
  const std::vector<std::uint32_t> other_src = {900, 1500};
  const std::vector<double> other = heat.compute(m.vertices, m.triangles, other_src).vertex_m;
  EXPECT_EQ(heat.last_stats().symbolic_analyses, 0u);
  EXPECT_EQ(heat.last_stats().reused_factorizations, 1u);
  EXPECT_EQ(heat.last_stats().numeric_factorizations, 1u);
  HeatGeodesics cold;
  EXPECT_EQ(other, cold.compute(m.vertices, m.triangles, other_src).vertex_m);
  // clear_cache starts over.
  heat.clear_cache();
  (void)heat.compute(m.vertices, m.triangles, src);
  EXPECT_EQ(heat.last_stats().symbolic_analyses, 1u);
}

TEST(HeatGeodesics, MovedVerticesAreRefactorizedAndGiveTheNewDistances) {
  // Same triangles, vertices scaled by 1.5 in x: the pattern holds, the values change.
  Mesh m = grid(40, 40, 0.02);
  const std::vector<std::uint32_t> src = {triangle_nearest(m, {0.39, 0.39, 0.0})};
  HeatGeodesics heat;
  (void)heat.compute(m.vertices, m.triangles, src);
  for (auto& v : m.vertices) v.x() *= 1.5f;
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  EXPECT_EQ(heat.last_stats().symbolic_analyses, 0u);
  EXPECT_EQ(heat.last_stats().numeric_factorizations, 2u);
  EXPECT_LE(mean_relative_error(d.vertex_m, exact(m, src, euclidean)), 0.03);
  HeatGeodesics cold;
  const std::vector<double> fresh = cold.compute(m.vertices, m.triangles, src).vertex_m;
  for (std::size_t v = 0; v < fresh.size(); ++v) EXPECT_NEAR(d.vertex_m[v], fresh[v], 1e-9);
}

TEST(HeatGeodesics, ChangedMeshGivesTheNewDistances) {
  // A plane first, then a sphere, then a finer plane: each time a new pattern.
  HeatGeodesics heat;
  const Mesh plane = grid(30, 30, 0.02);
  const std::vector<std::uint32_t> plane_src = {triangle_nearest(plane, {0.3, 0.3, 0.0})};
  (void)heat.compute(plane.vertices, plane.triangles, plane_src);
  const Mesh sphere = icosphere(4, 0.5);
  const std::vector<std::uint32_t> sphere_src = {0};
  const GeodesicDistances& d = heat.compute(sphere.vertices, sphere.triangles, sphere_src);
  EXPECT_EQ(heat.last_stats().symbolic_analyses, 1u);
  EXPECT_LE(mean_relative_error(d.vertex_m,
                                exact(sphere, sphere_src,
                                      [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                                        return 0.5 *
                                               std::acos(std::clamp(
                                                   a.normalized().dot(b.normalized()), -1.0, 1.0));
                                      })),
            0.03);
  const Mesh finer = grid(60, 60, 0.01);
  const std::vector<std::uint32_t> finer_src = {triangle_nearest(finer, {0.3, 0.3, 0.0})};
  const GeodesicDistances& f = heat.compute(finer.vertices, finer.triangles, finer_src);
  ASSERT_EQ(f.vertex_m.size(), finer.vertices.size());
  EXPECT_LE(mean_relative_error(f.vertex_m, exact(finer, finer_src, euclidean)), 0.03);
}

TEST(HeatGeodesics, OnlyTheChangedComponentIsRefactorized) {
  Mesh m = grid(20, 20, 0.02);
  Mesh other = grid(20, 20, 0.02);
  for (auto& v : other.vertices) v.z() += 0.5f;
  const auto first_other_vertex = m.vertices.size();
  const auto first_other_triangle = static_cast<std::uint32_t>(m.triangles.size());
  append(m, other);
  const std::vector<std::uint32_t> src = {3, first_other_triangle + 100};
  HeatGeodesics heat;
  (void)heat.compute(m.vertices, m.triangles, src);
  EXPECT_EQ(heat.last_stats().components, 2u);
  EXPECT_EQ(heat.last_stats().numeric_factorizations, 4u);
  // Move a vertex of the second plane only.
  m.vertices[first_other_vertex + 210].z() += 0.003f;
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  EXPECT_EQ(heat.last_stats().symbolic_analyses, 0u);
  EXPECT_EQ(heat.last_stats().numeric_factorizations, 2u);
  EXPECT_EQ(heat.last_stats().reused_factorizations, 2u);
  HeatGeodesics cold;
  const std::vector<double> fresh = cold.compute(m.vertices, m.triangles, src).vertex_m;
  for (std::size_t v = 0; v < fresh.size(); ++v) EXPECT_NEAR(d.vertex_m[v], fresh[v], 1e-9);
}

TEST(HeatGeodesics, SerialAndParallelFactorizationAgree) {
  const Mesh m = icosphere(4, 0.5);
  const std::vector<std::uint32_t> src = {42};
  HeatGeodesicsConfig serial;
  serial.parallel_factorization = false;
  HeatGeodesics a(serial), b;
  EXPECT_EQ(a.compute(m.vertices, m.triangles, src).vertex_m,
            b.compute(m.vertices, m.triangles, src).vertex_m);
}

TEST(HeatGeodesics, SupernodalAgreesWithSimplicial) {
  const Mesh m = icosphere(4, 0.5);
  const std::vector<std::uint32_t> src = {42};
  HeatGeodesicsConfig supernodal;
  supernodal.supernodal = true;
  HeatGeodesics a(supernodal), b;
  const std::vector<double> x = a.compute(m.vertices, m.triangles, src).vertex_m;
  const std::vector<double> y = b.compute(m.vertices, m.triangles, src).vertex_m;
  for (std::size_t v = 0; v < x.size(); ++v) EXPECT_NEAR(x[v], y[v], 1e-9);
}

TEST(HeatGeodesics, DegenerateTrianglesGiveNoNaN) {
  Mesh m = grid(30, 30, 0.02);
  const std::vector<std::uint32_t> src = {triangle_nearest(m, {0.29, 0.29, 0.0})};
  HeatGeodesics heat;
  const std::vector<double> clean = heat.compute(m.vertices, m.triangles, src).vertex_m;
  // Marching cubes' kinds of degeneracy: a vertex duplicated at the position of another (zero
  // edge), collinear vertices (zero area), a repeated index, a sliver of tiny but nonzero area,
  // and a vertex that only zero-area triangles reach.
  const auto n = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back(m.vertices[100]);                                     // n: copy of 100
  m.vertices.push_back(0.5f * (m.vertices[200] + m.vertices[201]));          // n+1: on edge 200-201
  m.vertices.push_back(m.vertices[300] + Eigen::Vector3f(0.01f, 1e-7f, 0));  // n+2: sliver apex
  m.triangles.push_back({100, 101, n});
  m.triangles.push_back({200, n + 1, 201});
  m.triangles.push_back({400, 400, 401});
  m.triangles.push_back({300, 301, n + 2});
  m.triangles.push_back({n, n + 1, n});
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  EXPECT_GE(heat.last_stats().degenerate_triangles, 4u);
  for (std::size_t v = 0; v < d.vertex_m.size(); ++v) {
    ASSERT_FALSE(std::isnan(d.vertex_m[v])) << v;
    ASSERT_TRUE(std::isfinite(d.vertex_m[v])) << v;
  }
  for (double x : d.triangle_m) ASSERT_FALSE(std::isnan(x));
  // The duplicated vertex is where vertex 100 is; the collinear one between 200 and 201.
  EXPECT_NEAR(d.vertex_m[n], d.vertex_m[100], 1e-6);
  EXPECT_NEAR(d.vertex_m[n + 1], 0.5 * (d.vertex_m[200] + d.vertex_m[201]), 0.02);
  // The rest of the mesh barely notices.
  for (std::uint32_t v = 0; v < n; ++v) EXPECT_NEAR(d.vertex_m[v], clean[v], 0.005) << v;
}

TEST(HeatGeodesics, DegenerateSourceTriangle) {
  Mesh m = grid(20, 20, 0.02);
  m.triangles.push_back({150, 150, 151});  // zero area, a source: its vertices are at 0
  const std::vector<std::uint32_t> src = {static_cast<std::uint32_t>(m.triangles.size() - 1)};
  HeatGeodesics heat;
  const GeodesicDistances& d = heat.compute(m.vertices, m.triangles, src);
  EXPECT_EQ(d.vertex_m[150], 0.0);
  EXPECT_EQ(d.vertex_m[151], 0.0);
  for (double x : d.vertex_m) ASSERT_TRUE(std::isfinite(x));
}

TEST(HeatGeodesics, BadInputThrowsAndChangesNothing) {
  Mesh m = grid(10, 10, 0.02);
  HeatGeodesics heat;
  const std::vector<std::uint32_t> src = {0};
  const std::vector<double> before = heat.compute(m.vertices, m.triangles, src).vertex_m;

  Mesh bad_index = m;
  bad_index.triangles[7][1] = static_cast<std::uint32_t>(m.vertices.size());
  EXPECT_THROW(heat.compute(bad_index.vertices, bad_index.triangles, src), std::invalid_argument);
  Mesh nan_vertex = m;
  nan_vertex.vertices[3].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(heat.compute(nan_vertex.vertices, nan_vertex.triangles, src), std::invalid_argument);
  Mesh inf_vertex = m;
  inf_vertex.vertices[3].z() = std::numeric_limits<float>::infinity();
  EXPECT_THROW(heat.compute(inf_vertex.vertices, inf_vertex.triangles, src), std::invalid_argument);
  const std::vector<std::uint32_t> bad_src = {static_cast<std::uint32_t>(m.triangles.size())};
  EXPECT_THROW(heat.compute(m.vertices, m.triangles, bad_src), std::invalid_argument);
  try {
    heat.compute(bad_index.vertices, bad_index.triangles, src);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 7"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  EXPECT_EQ(heat.distances().vertex_m, before);
  EXPECT_EQ(heat.compute(m.vertices, m.triangles, src).vertex_m, before);  // still usable

  EXPECT_THROW(dijkstra_vertex_distances(bad_index.vertices, bad_index.triangles, src),
               std::invalid_argument);
  EXPECT_THROW(dijkstra_vertex_distances(nan_vertex.vertices, nan_vertex.triangles, src),
               std::invalid_argument);

  for (const auto& bad : {HeatGeodesicsConfig{.time_step_factor = 0.0},
                          HeatGeodesicsConfig{.time_step_factor = std::nan("")},
                          HeatGeodesicsConfig{.max_distance_m = -1.0},
                          HeatGeodesicsConfig{.max_distance_m = std::nan("")},
                          HeatGeodesicsConfig{.domain_margin_m = -0.01}}) {
    EXPECT_THROW(HeatGeodesics{bad}, std::invalid_argument);
  }
}

TEST(HeatGeodesics, NoWorseThanDijkstraOnAnIrregularMesh) {
  // Jittered vertices, random diagonals: edges in all directions and of many lengths.
  const Mesh m = grid(50, 50, 0.02, /*random_diagonals=*/true, /*jitter=*/0.3);
  const std::vector<std::uint32_t> src = {triangle_nearest(m, {0.49, 0.49, 0.0})};
  const std::vector<double> truth = exact(m, src, euclidean);
  const double heat_err =
      mean_relative_error(HeatGeodesics().compute(m.vertices, m.triangles, src).vertex_m, truth);
  const double dijkstra_err =
      mean_relative_error(dijkstra_vertex_distances(m.vertices, m.triangles, src), truth);
  EXPECT_LE(heat_err, 0.03);
  EXPECT_LE(heat_err, dijkstra_err);
  RecordProperty("heat_mean_relative_error", std::to_string(heat_err));
  RecordProperty("dijkstra_mean_relative_error", std::to_string(dijkstra_err));
}

TEST(DijkstraVertexDistances, UpperBoundOfTheGeodesicOnAPlane) {
  const Mesh m = grid(30, 30, 0.02);
  const std::vector<std::uint32_t> src = {triangle_nearest(m, {0.29, 0.29, 0.0})};
  const std::vector<double> truth = exact(m, src, euclidean);
  const std::vector<double> d = dijkstra_vertex_distances(m.vertices, m.triangles, src);
  for (std::size_t v = 0; v < d.size(); ++v) {
    EXPECT_GE(d[v], truth[v] - 1e-6) << v;
    // Along the grid's edges and (half of the vertices') diagonals: within sqrt(2) everywhere.
    EXPECT_LE(d[v], std::sqrt(2.0) * truth[v] + 1e-6) << v;
  }
  for (std::uint32_t v : m.triangles[src[0]]) EXPECT_EQ(d[v], 0.0);
  // The cut-off, and a component without sources.
  Mesh two = m;
  Mesh other = grid(5, 5, 0.02);
  for (auto& v : other.vertices) v.z() += 1.0f;
  append(two, other);
  const std::vector<double> capped =
      dijkstra_vertex_distances(two.vertices, two.triangles, src, 0.1);
  for (std::size_t v = 0; v < capped.size(); ++v) {
    if (v >= m.vertices.size() || d[v] > 0.1) {
      EXPECT_EQ(capped[v], kInf) << v;
    } else {
      EXPECT_DOUBLE_EQ(capped[v], d[v]) << v;
    }
  }
}

}  // namespace
}  // namespace vantage::object_modeling
