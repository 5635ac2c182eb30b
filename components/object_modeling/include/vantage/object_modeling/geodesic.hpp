// Geodesic distances on a triangle mesh (the map's labeled mesh) from a set of source triangles
// (the likely-changed surface triangles, paper §7.3): the heat method of Crane, Weischedel and
// Wardetzky (2013) with CHOLMOD, and Dijkstra over mesh edges as the slow reference.
//
// Mesh: vertices in metres in one frame (the map's world frame W; distances do not depend on
// it), triangles as vertex index triples, neighbouring triangles sharing vertices (as
// mapping::LabeledMesh). Winding does not matter. Distances are measured from the source
// triangles' vertices: every vertex of a source triangle is at distance 0.
//
// The heat method, per connected component that holds a source:
//   (M + t L) u = delta_sources            heat after one implicit step of length t
//   X = -grad u / |grad u|                 per triangle
//   L phi = -div X, phi fixed on the pins  Poisson; distance = phi
// L: the cotangent Laplacian (the positive semidefinite stiffness matrix), M: the lumped
// (barycentric) mass matrix, t = time_step_factor * h^2 with h the mean edge length of the
// component (Crane et al.'s choice for factor 1). The pins are a Dirichlet condition, by a penalty
// on the diagonal: phi = 0 on the source vertices, and on their neighbours phi = the length of
// the edge to the nearest source vertex. Without it (Crane et al. shift phi so that its minimum
// over the sources is 0) a source region of radius r comes out with distances about r too long,
// since phi grows from the region's middle; the pinned first ring removes most of the error where
// the distance is a cone, at a point source. Both matrices have the pattern of L: one symbolic
// analysis (AMD ordering) serves both.
// Accuracy (tests/object_modeling): mean relative error 1-2 % on planes, spheres and box
// surfaces at 2 cm; pointwise a few mm, more along the axes of a regular grid.
//
// Degenerate triangles (marching cubes makes them): one whose area is (nearly) zero, relative to
// its longest edge squared, is kept for connectivity but contributes nothing to L, M or the
// gradient (its cotangents are not defined); vertices that only such triangles reach get their
// distance by Dijkstra over mesh edges from the solved vertices next to them. In the other
// triangles angles below 1e-3 rad are raised to it before the cotangents are taken (|cot| <=
// 1000), the largest angle lowered by as much, so that each triangle's stiffness stays positive
// semidefinite (clamping a cotangent alone would not keep it so).
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "vantage/mapping/mesh.hpp"

namespace vantage::object_modeling {

struct HeatGeodesicsConfig {
  // t = time_step_factor * h^2, h = mean edge length (m) of the component; 1 per Crane et al.
  double time_step_factor = 1.0;
  // Distances above this are +inf. When finite, only the part of the mesh within Euclidean
  // distance max_distance_m + domain_margin_m of a source vertex is solved (a geodesic is never
  // shorter than the straight line, so every distance up to max_distance_m stays right); the
  // margin keeps the artificial boundary of the cut away from the distances that are reported.
  double max_distance_m = std::numeric_limits<double>::infinity();
  double domain_margin_m = 0.05;  // about 4 edge lengths of a 2 cm map mesh
  // Factor the Poisson matrix beside the heat step (tbb::parallel_invoke in the caller's task
  // arena: an arena of concurrency 1 makes it serial). The results are the same either way.
  bool parallel_factorization = true;
  // CHOLMOD's supernodal factorization instead of simplicial LDL^T. Simplicial was faster on
  // mesh Laplacians on these machines (small supernodes; DEPENDENCIES.md).
  bool supernodal = false;
};

// Per-vertex and per-triangle geodesic distance in metres. +inf: in a connected component that
// holds no source, or farther than max_distance_m (heat method) / the cut-off (Dijkstra).
struct GeodesicDistances {
  std::vector<double> vertex_m;  // one per mesh vertex
  // One per mesh triangle: the mean of its three vertices' distances (the distance at the
  // centroid under linear interpolation, where view targets sit); +inf when any vertex is +inf.
  std::vector<double> triangle_m;
};

// What the last compute() did and where its time went (wall clock, ms).
struct HeatGeodesicsStats {
  std::size_t solved_vertices = 0;         // vertices of the solved components
  std::size_t solved_triangles = 0;        // non-degenerate triangles of the solved components
  std::size_t components = 0;              // connected components solved (each holds a source)
  std::size_t degenerate_triangles = 0;    // zero-area triangles met in the domain (skipped)
  std::size_t filled_vertices = 0;         // reached only through them: Dijkstra from neighbours
  std::size_t symbolic_analyses = 0;       // components ordered and analysed (pattern changed)
  std::size_t numeric_factorizations = 0;  // matrices factorized (two per changed component)
  std::size_t reused_factorizations = 0;   // matrices unchanged: the cached factor was used as is
  std::size_t failed_factorizations = 0;   // not positive definite: that component got Dijkstra
  double setup_ms = 0.0;           // validation, vertex->triangle table, domain and components
  double assembly_ms = 0.0;        // L, M, both matrices, comparison with the cached ones
  double analysis_ms = 0.0;        // CHOLMOD ordering + symbolic factorization
  double heat_factor_ms = 0.0;     // numeric factorization of M + tL
  double poisson_factor_ms = 0.0;  // numeric factorization of the Poisson matrix
  double heat_solve_ms = 0.0;      // heat solve
  double gradient_ms = 0.0;        // normalized gradient field and its divergence
  double poisson_solve_ms = 0.0;   // Poisson solve
  double output_ms = 0.0;          // cap, fill, per-triangle distances
  double total_ms = 0.0;           // the whole call (the factorizations may overlap)
};

// Heat-method geodesics that keep their factorizations between calls.
//
// Caching: after each call the instance keeps, per solved component, both matrices and their
// CHOLMOD factors. A component of the next call whose matrix pattern (local vertex order = mesh
// vertex order, same triangles) matches a kept one reuses its symbolic analysis, and each of its
// two numeric factors whose matrix values match too: the heat matrix depends on the vertex
// positions only, the Poisson matrix also on the sources (the pins). An unchanged mesh and
// sources cost the assembly and the two solves; new sources on it, one numeric factorization;
// moved vertices, two; a changed connectivity or vertex order (a re-meshed map: the
// IncrementalMesher moves vertices into the holes it leaves), an analysis and two factorizations.
// When max_distance_m is finite the domain follows the sources, so new sources may change the
// pattern too. Components not matched are freed.
//
// Cost (perf/bench_object_modeling, SIMENV2 map at 2 cm, this 2-core machine): with
// max_distance_m = 1 the domain is ~34k vertices, and an update after a new frame (a new
// pattern) takes 75-150 ms: two numeric factorizations of ~40 ms each (overlapped when both cores
// are free, ~2x slower each when another process holds a core), the AMD analysis 15-20 ms, the
// rest ~20 ms. The same mesh again: ~15 ms (setup, assembly, two solves). max_distance_m = 0.5
// (13.5k vertices): 15-25 ms.
//
// Thread safety: one thread at a time uses an instance (compute is not reentrant); separate
// instances are independent. compute() may run the two factorizations on two TBB threads.
class HeatGeodesics {
 public:
  // Throws std::invalid_argument when a config value is out of range (time_step_factor not
  // positive and finite, max_distance_m not positive or NaN, domain_margin_m negative or not
  // finite).
  explicit HeatGeodesics(HeatGeodesicsConfig config = {});
  ~HeatGeodesics();
  HeatGeodesics(const HeatGeodesics&) = delete;
  HeatGeodesics& operator=(const HeatGeodesics&) = delete;

  // Distances from the vertices of source_triangles (indices into triangles; duplicates are
  // fine, none gives all +inf). The result stays valid until the next call or destruction.
  // Throws std::invalid_argument with a one-line message, before changing anything, when a
  // triangle refers to a vertex index out of range, a vertex coordinate is NaN or infinite, a
  // source index is out of range, or the mesh has more than 2^31 - 1 vertices. std::bad_alloc
  // when CHOLMOD runs out of memory, std::runtime_error for another CHOLMOD error (the cache is
  // then cleared). A matrix that is not positive definite (cannot happen in exact arithmetic) is
  // no error: that component gets Dijkstra's distances and last_stats() counts it.
  const GeodesicDistances& compute(std::span<const Eigen::Vector3f> vertices_m,
                                   std::span<const std::array<std::uint32_t, 3>> triangles,
                                   std::span<const std::uint32_t> source_triangles);
  // The same on a map mesh (vertices_m and triangles; the labels play no part).
  const GeodesicDistances& compute(const mapping::LabeledMesh& mesh,
                                   std::span<const std::uint32_t> source_triangles);

  const GeodesicDistances& distances() const { return distances_; }
  const HeatGeodesicsStats& last_stats() const { return stats_; }
  const HeatGeodesicsConfig& config() const { return config_; }
  // Frees every kept matrix and factor: the next call starts cold.
  void clear_cache();

  struct Impl;

 private:
  HeatGeodesicsConfig config_;
  GeodesicDistances distances_;
  HeatGeodesicsStats stats_;
  std::unique_ptr<Impl> impl_;
};

// Reference: multi-source Dijkstra over mesh edges with Euclidean edge lengths (m), from the
// vertices of source_triangles; +inf where no source is reachable or beyond max_distance_m.
// Paths along edges overestimate geodesics (by up to about 8 % on a regular grid), so this is a
// cross-check and an upper bound, not the exact distance. Reentrant. Throws
// std::invalid_argument on the same bad input as HeatGeodesics::compute.
std::vector<double> dijkstra_vertex_distances(
    std::span<const Eigen::Vector3f> vertices_m,
    std::span<const std::array<std::uint32_t, 3>> triangles,
    std::span<const std::uint32_t> source_triangles,
    double max_distance_m = std::numeric_limits<double>::infinity());

}  // namespace vantage::object_modeling
