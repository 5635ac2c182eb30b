// Heat-method geodesics with CHOLMOD, and the Dijkstra reference. See geodesic.hpp for the
// contract; this file says how.
#include "vantage/object_modeling/geodesic.hpp"

#include <cholmod.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <new>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace vantage::object_modeling {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A triangle is degenerate (zero area) when twice its area is below this fraction of its longest
// edge squared: its angles are undefined; it keeps the mesh connected and nothing else.
constexpr double kDegenerateAreaRatio = 1e-9;
// Angles below this (rad) are raised to it, and the largest angle lowered by as much, before
// the cotangents are taken: |cot| stays below ~1/kMinAngle, and the clamped angles still sum to
// pi, so each triangle's stiffness matrix stays positive semidefinite (a clamped cotangent alone
// would not keep it so). Marching cubes makes such slivers where the surface grazes a voxel corner.
constexpr double kMinAngleRad = 1e-3;
const double kMaxCot = 1.0 / std::tan(kMinAngleRad);
// The Poisson step's penalty on a pinned vertex's diagonal, relative to the diagonal: phi there
// comes within ~1e-8 of its target, and eliminating such a row early or late in the
// factorization changes the others by as little (it is as if the row were removed).
constexpr double kPin = 1e8;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

using Triangles = std::span<const std::array<std::uint32_t, 3>>;
using Vertices = std::span<const Eigen::Vector3f>;

Eigen::Vector3d position(Vertices vertices, std::uint32_t v) {
  return vertices[v].cast<double>();
}

// One-line messages naming the offending element; nothing is changed before they are thrown.
void validate(Vertices vertices, Triangles triangles, std::span<const std::uint32_t> sources,
              const char* who) {
  char what[256];
  if (vertices.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    std::snprintf(what, sizeof what, "%s: %zu vertices, more than 2^31 - 1", who, vertices.size());
    throw std::invalid_argument(what);
  }
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    if (!vertices[v].allFinite()) {
      std::snprintf(what, sizeof what, "%s: vertex %zu is not finite (%g, %g, %g)", who, v,
                    vertices[v].x(), vertices[v].y(), vertices[v].z());
      throw std::invalid_argument(what);
    }
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (std::uint32_t v : triangles[t]) {
      if (v >= vertices.size()) {
        std::snprintf(what, sizeof what,
                      "%s: triangle %zu refers to vertex %u, but the mesh has %zu vertices", who, t,
                      v, vertices.size());
        throw std::invalid_argument(what);
      }
    }
  }
  for (std::uint32_t s : sources) {
    if (s >= triangles.size()) {
      std::snprintf(what, sizeof what,
                    "%s: source triangle %u is out of range (the mesh has %zu triangles)", who, s,
                    triangles.size());
      throw std::invalid_argument(what);
    }
  }
}

// Vertex -> incident triangles, compressed rows.
struct VertexTriangles {
  std::vector<std::uint32_t> offsets;  // size vertex count + 1
  std::vector<std::uint32_t> triangles;

  void build(std::size_t vertex_count, Triangles mesh) {
    offsets.assign(vertex_count + 1, 0);
    for (const auto& tri : mesh)
      for (std::uint32_t v : tri) ++offsets[v + 1];
    for (std::size_t v = 0; v < vertex_count; ++v) offsets[v + 1] += offsets[v];
    triangles.resize(offsets[vertex_count]);
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::uint32_t t = 0; t < mesh.size(); ++t)
      for (std::uint32_t v : mesh[t]) triangles[fill[v]++] = t;
  }
  std::span<const std::uint32_t> of(std::uint32_t v) const {
    return {triangles.data() + offsets[v], triangles.data() + offsets[v + 1]};
  }
};

// "Is any source point within radius of q?", exactly, by a small k-d tree over the source
// vertices with axis-aligned node boxes: a query stops at the first point inside the radius
// and skips every node whose box lies farther away, so vertices well inside or well outside
// the radius cost a few box tests.
class SourceProximity {
 public:
  void build(std::vector<Eigen::Vector3d> points, double radius_m) {
    points_ = std::move(points);
    radius2_ = radius_m * radius_m;
    nodes_.clear();
    if (!points_.empty()) build_node(0, static_cast<std::uint32_t>(points_.size()));
  }

  bool within(const Eigen::Vector3d& q) const {
    if (nodes_.empty()) return false;
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      const Eigen::Vector3d gap =
          (node.lo - q).cwiseMax(Eigen::Vector3d::Zero()).cwiseMax(q - node.hi);
      if (gap.squaredNorm() > radius2_) continue;
      if (node.left < 0) {
        for (std::uint32_t k = node.begin; k < node.end; ++k)
          if ((points_[k] - q).squaredNorm() <= radius2_) return true;
        continue;
      }
      // The child nearer to q goes on top: its points are likelier to end the query.
      const Node& left = nodes_[node.left];
      const Node& right = nodes_[node.right];
      const double dl = (0.5 * (left.lo + left.hi) - q).squaredNorm();
      const double dr = (0.5 * (right.lo + right.hi) - q).squaredNorm();
      stack[top++] = static_cast<std::uint32_t>(dl < dr ? node.right : node.left);
      stack[top++] = static_cast<std::uint32_t>(dl < dr ? node.left : node.right);
    }
    return false;
  }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    std::uint32_t begin = 0, end = 0;
    std::int32_t left = -1, right = -1;  // leaf when left < 0
  };
  static constexpr std::uint32_t kLeafSize = 8;

  // Median split along the box's longest axis; depth stays below log2(points / leaf) + 1 < 64.
  std::int32_t build_node(std::uint32_t begin, std::uint32_t end) {
    const auto index = static_cast<std::int32_t>(nodes_.size());
    nodes_.emplace_back();
    Eigen::Vector3d lo = points_[begin], hi = points_[begin];
    for (std::uint32_t k = begin + 1; k < end; ++k) {
      lo = lo.cwiseMin(points_[k]);
      hi = hi.cwiseMax(points_[k]);
    }
    nodes_[index].lo = lo;
    nodes_[index].hi = hi;
    nodes_[index].begin = begin;
    nodes_[index].end = end;
    if (end - begin <= kLeafSize) return index;
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(
        points_.begin() + begin, points_.begin() + mid, points_.begin() + end,
        [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[axis] < b[axis]; });
    const std::int32_t left = build_node(begin, mid);
    const std::int32_t right = build_node(mid, end);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
  }

  std::vector<Eigen::Vector3d> points_;
  std::vector<Node> nodes_;
  double radius2_ = 0.0;
};

// Cotangents of a triangle's angles at its vertices a, b, c (the weights of the opposite
// edges), with the angles clamped as kMinAngleRad says. Twice the area is `cross_norm` > 0.
std::array<double, 3> clamped_cotangents(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& c, double cross_norm) {
  const std::array<double, 3> dots = {(b - a).dot(c - a), (c - b).dot(a - b), (a - c).dot(b - c)};
  std::array<double, 3> cot = {dots[0] / cross_norm, dots[1] / cross_norm, dots[2] / cross_norm};
  if (std::max({cot[0], cot[1], cot[2]}) <= kMaxCot) return cot;  // the common case: no trig
  std::array<double, 3> angle;
  for (int k = 0; k < 3; ++k) angle[k] = std::atan2(cross_norm, dots[k]);
  double raised = 0.0;
  for (double& theta : angle) {
    if (theta < kMinAngleRad) {
      raised += kMinAngleRad - theta;
      theta = kMinAngleRad;
    }
  }
  const auto largest = std::max_element(angle.begin(), angle.end());
  *largest -= raised;
  for (int k = 0; k < 3; ++k) cot[k] = 1.0 / std::tan(angle[k]);
  return cot;
}

// A cholmod_common configured once: simplicial (or supernodal) LDL^T, AMD only, silent (the
// status is checked after every call).
struct CholmodCommon {
  cholmod_common c;
  explicit CholmodCommon(bool supernodal) {
    cholmod_start(&c);
    c.print = 0;
    c.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_AMD;
    c.postorder = 1;
  }
  ~CholmodCommon() { cholmod_finish(&c); }
  CholmodCommon(const CholmodCommon&) = delete;
  CholmodCommon& operator=(const CholmodCommon&) = delete;
};

// Throws for CHOLMOD's errors (negative status); warnings are the caller's to read.
void check_cholmod(const cholmod_common& c, const char* call) {
  if (c.status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
  if (c.status < 0) {
    throw std::runtime_error(std::string("HeatGeodesics: CHOLMOD ") + call + " failed (status " +
                             std::to_string(c.status) + ")");
  }
}

// A column vector over caller-owned memory, for cholmod_solve2's right-hand side.
cholmod_dense dense_view(std::vector<double>& values) {
  cholmod_dense d{};
  d.nrow = values.size();
  d.ncol = 1;
  d.nzmax = values.size();
  d.d = values.size();
  d.x = values.data();
  d.z = nullptr;
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

// cholmod_solve2's solution and workspaces, kept between calls (one set per common).
struct SolveWorkspace {
  cholmod_dense* x = nullptr;
  cholmod_dense* y = nullptr;
  cholmod_dense* e = nullptr;
  void free(cholmod_common& c) {
    cholmod_free_dense(&x, &c);
    cholmod_free_dense(&y, &c);
    cholmod_free_dense(&e, &c);
  }
};

// Solves A x = b with a numeric factor; x overwrites b.
void solve_in_place(cholmod_factor* factor, std::vector<double>& b, SolveWorkspace& ws,
                    cholmod_common& c) {
  cholmod_dense rhs = dense_view(b);
  const int solved =
      cholmod_solve2(CHOLMOD_A, factor, &rhs, nullptr, &ws.x, nullptr, &ws.y, &ws.e, &c);
  check_cholmod(c, "solve");
  if (!solved) throw std::runtime_error("HeatGeodesics: CHOLMOD solve failed");
  std::memcpy(b.data(), ws.x->x, b.size() * sizeof(double));
}

enum TriangleState : std::uint8_t {
  kUnclassified = 0,
  kUsable,      // in the domain, non-degenerate, not yet in a component
  kAssigned,    // in a solved component
  kDegenerate,  // in the domain, zero area
  kOutside,     // a vertex lies beyond the domain radius
};

enum VertexNear : std::uint8_t { kNearUnknown = 0, kNear, kFar };

}  // namespace

// One solved component's matrices (upper triangles, CSC, sorted) and factors, kept for the next
// call. Both matrices have the same pattern.
struct CachedComponent {
  cholmod_sparse* heat_matrix = nullptr;
  cholmod_sparse* poisson_matrix = nullptr;
  cholmod_factor* heat_factor = nullptr;
  cholmod_factor* poisson_factor = nullptr;
  bool heat_factor_current = false;  // numeric factor of heat_matrix's present values
  bool poisson_factor_current = false;
  bool claimed = false;  // matched by a component of the present call
};

struct HeatGeodesics::Impl {
  explicit Impl(bool supernodal) : heat_common(supernodal), poisson_common(supernodal) {}
  ~Impl() {
    for (CachedComponent& c : cache) free_component(c);
    heat_ws.free(heat_common.c);
    poisson_ws.free(poisson_common.c);
  }

  // Two commons, so that the two factorizations may run at once: CHOLMOD's workspace and
  // statistics live in the common. The heat matrix and factor belong to heat_common, the
  // Poisson ones to poisson_common.
  CholmodCommon heat_common;
  CholmodCommon poisson_common;
  SolveWorkspace heat_ws, poisson_ws;
  std::vector<CachedComponent> cache;

  // The previous call's triangles, to reuse vertex_triangles when they did not change.
  std::vector<std::array<std::uint32_t, 3>> previous_triangles;
  std::size_t previous_vertex_count = 0;
  bool has_vertex_triangles = false;
  VertexTriangles vertex_triangles;

  // Per-call scratch, kept for its capacity.
  std::vector<std::uint8_t> is_source, near_state, triangle_state;
  std::vector<std::int32_t> component_of, local_index;
  std::vector<std::uint32_t> source_vertices, queue, degenerate;
  std::vector<std::uint32_t> component_vertex_offsets, component_vertices;
  std::vector<std::uint32_t> component_triangle_offsets, component_triangles;
  std::vector<std::uint8_t> component_solved;
  SourceProximity proximity;
  // Assembly of one component.
  std::vector<std::array<std::int32_t, 3>> local_triangles;
  std::vector<std::array<double, 3>> cotangents;
  std::vector<double> diagonal, mass, pin_m;
  std::vector<std::int32_t> column_count, column_fill, col_ptr, row_index;
  std::vector<double> entry_weight, heat_values, poisson_values;
  std::vector<double> heat_rhs, poisson_rhs;

  void free_component(CachedComponent& c) {
    cholmod_free_sparse(&c.heat_matrix, &heat_common.c);
    cholmod_free_sparse(&c.poisson_matrix, &poisson_common.c);
    cholmod_free_factor(&c.heat_factor, &heat_common.c);
    cholmod_free_factor(&c.poisson_factor, &poisson_common.c);
  }

  void compute(const HeatGeodesicsConfig& config, Vertices vertices, Triangles triangles,
               std::span<const std::uint32_t> sources, GeodesicDistances& out,
               HeatGeodesicsStats& stats);

 private:
  bool vertex_near(Vertices vertices, std::uint32_t v, bool restricted) {
    if (!restricted) return true;
    if (near_state[v] == kNearUnknown)
      near_state[v] = proximity.within(position(vertices, v)) ? kNear : kFar;
    return near_state[v] == kNear;
  }
  std::uint8_t classify(Vertices vertices, Triangles triangles, std::uint32_t t, bool restricted,
                        HeatGeodesicsStats& stats);
  // Assembles component c's two matrices (local_triangles, cotangents, col_ptr, row_index,
  // heat_values, poisson_values).
  void assemble(const HeatGeodesicsConfig& config, Vertices vertices, Triangles triangles,
                std::uint32_t c);
  CachedComponent& match_or_create(HeatGeodesicsStats& stats);
  bool solve_component(const HeatGeodesicsConfig& config, Vertices vertices, Triangles triangles,
                       std::uint32_t c, GeodesicDistances& out, HeatGeodesicsStats& stats);
  void fill_unsolved(const HeatGeodesicsConfig& config, Vertices vertices, Triangles triangles,
                     bool restricted, GeodesicDistances& out, HeatGeodesicsStats& stats);
};

std::uint8_t HeatGeodesics::Impl::classify(Vertices vertices, Triangles triangles, std::uint32_t t,
                                           bool restricted, HeatGeodesicsStats& stats) {
  if (triangle_state[t] != kUnclassified) return triangle_state[t];
  const auto& tri = triangles[t];
  for (std::uint32_t v : tri) {
    if (!vertex_near(vertices, v, restricted)) return triangle_state[t] = kOutside;
  }
  const Eigen::Vector3d a = position(vertices, tri[0]), b = position(vertices, tri[1]),
                        c = position(vertices, tri[2]);
  const double cross = (b - a).cross(c - a).norm();
  const double longest2 =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  if (!(cross > kDegenerateAreaRatio * longest2)) {  // also catches longest2 == 0
    degenerate.push_back(t);
    ++stats.degenerate_triangles;
    return triangle_state[t] = kDegenerate;
  }
  return triangle_state[t] = kUsable;
}

void HeatGeodesics::Impl::assemble(const HeatGeodesicsConfig& config, Vertices vertices,
                                   Triangles triangles, std::uint32_t c) {
  const std::uint32_t vbegin = component_vertex_offsets[c], vend = component_vertex_offsets[c + 1];
  const std::uint32_t tbegin = component_triangle_offsets[c],
                      tend = component_triangle_offsets[c + 1];
  const auto n = static_cast<std::int32_t>(vend - vbegin);
  const std::size_t tcount = tend - tbegin;

  // Geometry: cotangents, lumped mass, mean edge length.
  local_triangles.resize(tcount);
  cotangents.resize(tcount);
  mass.assign(n, 0.0);
  double edge_sum = 0.0;
  for (std::size_t k = 0; k < tcount; ++k) {
    const auto& tri = triangles[component_triangles[tbegin + k]];
    const Eigen::Vector3d a = position(vertices, tri[0]), b = position(vertices, tri[1]),
                          p = position(vertices, tri[2]);
    const double cross = (b - a).cross(p - a).norm();
    cotangents[k] = clamped_cotangents(a, b, p, cross);
    for (int i = 0; i < 3; ++i) {
      local_triangles[k][i] = local_index[tri[i]];
      mass[local_triangles[k][i]] += cross / 6.0;  // a third of the area
    }
    edge_sum += (b - a).norm() + (p - b).norm() + (a - p).norm();
  }
  const double h = edge_sum / (3.0 * static_cast<double>(tcount));
  const double t = config.time_step_factor * h * h;

  // Off-diagonal entries (upper triangle: row < column) by counting sort on the column, then
  // each column's few rows sorted and merged; the diagonal comes last in its column.
  column_count.assign(n + 1, 0);
  for (const auto& tri : local_triangles)
    for (int k = 0; k < 3; ++k) ++column_count[std::max(tri[(k + 1) % 3], tri[(k + 2) % 3]) + 1];
  column_fill.resize(n + 1);
  column_fill[0] = 0;
  for (std::int32_t j = 0; j < n; ++j)
    column_fill[j + 1] = column_fill[j] + column_count[j + 1] + 1;
  const std::int32_t raw_entries = column_fill[n];
  row_index.resize(raw_entries);
  entry_weight.resize(raw_entries);
  col_ptr.assign(column_fill.begin(), column_fill.end());  // start of each column's raw entries
  diagonal.assign(n, 0.0);
  for (std::size_t k = 0; k < tcount; ++k) {
    const auto& tri = local_triangles[k];
    for (int o = 0; o < 3; ++o) {  // the edge opposite vertex o, weight cot(o) / 2
      const std::int32_t a = tri[(o + 1) % 3], b = tri[(o + 2) % 3];
      const double w = 0.5 * cotangents[k][o];
      const std::int32_t col = std::max(a, b);
      const std::int32_t at = column_fill[col]++;
      row_index[at] = std::min(a, b);
      entry_weight[at] = w;
      diagonal[a] += w;
      diagonal[b] += w;
    }
  }
  heat_values.resize(raw_entries);
  poisson_values.resize(raw_entries);
  // The Poisson step's Dirichlet condition, by a penalty (kPin times the diagonal added), which
  // keeps the pattern of L: 0 on the sources, and on their neighbours the length of the edge to
  // the nearest source vertex (the exact distance there, where a linear interpolation of the
  // distance's cone around a source fits worst).
  const std::uint32_t* vertex_of = component_vertices.data() + vbegin;
  pin_m.assign(n, kInf);
  for (std::int32_t j = 0; j < n; ++j)
    if (is_source[vertex_of[j]]) pin_m[j] = 0.0;
  for (const auto& tri : local_triangles) {
    for (std::int32_t source : tri) {
      if (pin_m[source] != 0.0) continue;
      for (std::int32_t neighbour : tri) {
        if (pin_m[neighbour] == 0.0) continue;
        const double edge_m =
            (position(vertices, vertex_of[neighbour]) - position(vertices, vertex_of[source]))
                .norm();
        pin_m[neighbour] = std::min(pin_m[neighbour], edge_m);
      }
    }
  }
  std::int32_t out = 0;
  for (std::int32_t j = 0; j < n; ++j) {
    const std::int32_t begin = col_ptr[j], end = column_fill[j];
    // Insertion sort of (row, weight) pairs: columns hold a vertex's few lower neighbours.
    for (std::int32_t x = begin + 1; x < end; ++x) {
      const std::int32_t r = row_index[x];
      const double w = entry_weight[x];
      std::int32_t y = x - 1;
      while (y >= begin && row_index[y] > r) {
        row_index[y + 1] = row_index[y];
        entry_weight[y + 1] = entry_weight[y];
        --y;
      }
      row_index[y + 1] = r;
      entry_weight[y + 1] = w;
    }
    col_ptr[j] = out;
    for (std::int32_t x = begin; x < end;) {
      const std::int32_t r = row_index[x];
      double w = 0.0;
      for (; x < end && row_index[x] == r; ++x) w += entry_weight[x];
      row_index[out] = r;
      heat_values[out] = -t * w;
      poisson_values[out] = -w;
      ++out;
    }
    row_index[out] = j;
    heat_values[out] = mass[j] + t * diagonal[j];
    poisson_values[out] = std::isfinite(pin_m[j]) ? (1.0 + kPin) * diagonal[j] : diagonal[j];
    ++out;
  }
  col_ptr[n] = out;
  row_index.resize(out);
  heat_values.resize(out);
  poisson_values.resize(out);
}

CachedComponent& HeatGeodesics::Impl::match_or_create(HeatGeodesicsStats& stats) {
  const std::size_t n = col_ptr.size() - 1, nnz = row_index.size();
  for (CachedComponent& cached : cache) {
    if (cached.claimed || cached.heat_matrix->ncol != n) continue;
    const auto* p = static_cast<const std::int32_t*>(cached.heat_matrix->p);
    if (static_cast<std::size_t>(p[n]) != nnz) continue;
    if (std::memcmp(p, col_ptr.data(), (n + 1) * sizeof(std::int32_t)) != 0 ||
        std::memcmp(cached.heat_matrix->i, row_index.data(), nnz * sizeof(std::int32_t)) != 0)
      continue;
    cached.claimed = true;
    // Same pattern: the symbolic analysis holds; the numeric factors hold if the values do.
    if (std::memcmp(cached.heat_matrix->x, heat_values.data(), nnz * sizeof(double)) != 0) {
      std::memcpy(cached.heat_matrix->x, heat_values.data(), nnz * sizeof(double));
      cached.heat_factor_current = false;
    }
    if (std::memcmp(cached.poisson_matrix->x, poisson_values.data(), nnz * sizeof(double)) != 0) {
      std::memcpy(cached.poisson_matrix->x, poisson_values.data(), nnz * sizeof(double));
      cached.poisson_factor_current = false;
    }
    return cached;
  }
  // New pattern: both matrices, one analysis, its copy for the Poisson factor.
  CachedComponent fresh;
  const auto allocate = [&](cholmod_common& c, const std::vector<double>& values) {
    cholmod_sparse* m = cholmod_allocate_sparse(n, n, nnz, /*sorted=*/1, /*packed=*/1,
                                                /*stype=*/1, CHOLMOD_REAL, &c);
    check_cholmod(c, "allocate_sparse");
    std::memcpy(m->p, col_ptr.data(), (n + 1) * sizeof(std::int32_t));
    std::memcpy(m->i, row_index.data(), nnz * sizeof(std::int32_t));
    std::memcpy(m->x, values.data(), nnz * sizeof(double));
    return m;
  };
  cache.push_back(fresh);
  CachedComponent& made = cache.back();
  made.claimed = true;
  made.heat_matrix = allocate(heat_common.c, heat_values);
  made.poisson_matrix = allocate(poisson_common.c, poisson_values);
  const auto t0 = Clock::now();
  made.heat_factor = cholmod_analyze(made.heat_matrix, &heat_common.c);
  check_cholmod(heat_common.c, "analyze");
  made.poisson_factor = cholmod_copy_factor(made.heat_factor, &poisson_common.c);
  check_cholmod(poisson_common.c, "copy_factor");
  stats.analysis_ms += ms_since(t0);
  ++stats.symbolic_analyses;
  return made;
}

bool HeatGeodesics::Impl::solve_component(const HeatGeodesicsConfig& config, Vertices vertices,
                                          Triangles triangles, std::uint32_t c,
                                          GeodesicDistances& out, HeatGeodesicsStats& stats) {
  const std::uint32_t vbegin = component_vertex_offsets[c], vend = component_vertex_offsets[c + 1];
  const std::size_t n = vend - vbegin;
  const std::uint32_t tbegin = component_triangle_offsets[c];

  auto t0 = Clock::now();
  const double analysis_before = stats.analysis_ms;
  CachedComponent& cached = match_or_create(stats);
  stats.assembly_ms += ms_since(t0) - (stats.analysis_ms - analysis_before);

  // A numeric factorization; false when the matrix was not positive definite (CHOLMOD's
  // warning; the factor is then incomplete).
  const auto factorize = [](cholmod_sparse* matrix, cholmod_factor* factor, cholmod_common& cc) {
    cholmod_factorize(matrix, factor, &cc);
    check_cholmod(cc, "factorize");
    return cc.status != CHOLMOD_NOT_POSDEF && factor->minor == factor->n;
  };
  // Heat step, then the gradient field and its divergence; the Poisson factorization beside it.
  bool heat_ok = true, poisson_ok = true, heat_factorized = false, poisson_factorized = false;
  double heat_factor_ms = 0.0, heat_solve_ms = 0.0, gradient_ms = 0.0, poisson_factor_ms = 0.0;
  const auto heat_branch = [&] {
    auto t1 = Clock::now();
    if (!cached.heat_factor_current) {
      heat_ok = factorize(cached.heat_matrix, cached.heat_factor, heat_common.c);
      cached.heat_factor_current = heat_ok;
      heat_factorized = true;
    }
    heat_factor_ms = ms_since(t1);
    if (!heat_ok) return;
    t1 = Clock::now();
    heat_rhs.assign(n, 0.0);
    for (std::uint32_t k = vbegin; k < vend; ++k)
      if (is_source[component_vertices[k]]) heat_rhs[k - vbegin] = 1.0;
    solve_in_place(cached.heat_factor, heat_rhs, heat_ws, heat_common.c);
    heat_solve_ms = ms_since(t1);

    t1 = Clock::now();
    // X = -grad u / |grad u| per triangle. div X at a vertex: over its triangles, half the sum,
    // over the triangle's two edges e from the vertex, of cot(the angle opposite e) (e . X)
    // (Crane et al. 2013). Then L phi = -div X, L being the positive semidefinite stiffness
    // matrix.
    poisson_rhs.assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k)
      if (std::isfinite(pin_m[k]) && pin_m[k] > 0.0) poisson_rhs[k] = kPin * diagonal[k] * pin_m[k];
    for (std::size_t k = 0; k < local_triangles.size(); ++k) {
      const auto& tri = triangles[component_triangles[tbegin + k]];
      const Eigen::Vector3d p[3] = {position(vertices, tri[0]), position(vertices, tri[1]),
                                    position(vertices, tri[2])};
      const auto& lt = local_triangles[k];
      const double u[3] = {heat_rhs[lt[0]], heat_rhs[lt[1]], heat_rhs[lt[2]]};
      // grad u = N x (sum_i u_i e_i) / (2A), e_i the edge opposite i (counter-clockwise), N the
      // unit normal; normal2a = 2A N, so grad u is parallel to normal2a x sum.
      const Eigen::Vector3d normal2a = (p[1] - p[0]).cross(p[2] - p[0]);
      const Eigen::Vector3d sum =
          u[0] * (p[2] - p[1]) + u[1] * (p[0] - p[2]) + u[2] * (p[1] - p[0]);
      const Eigen::Vector3d grad = normal2a.cross(sum);
      const double norm = grad.norm();
      if (!(norm > 0.0) || !std::isfinite(norm)) continue;  // no heat difference (underflow)
      const Eigen::Vector3d x = -grad / norm;
      const auto& cot = cotangents[k];
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, l = (i + 2) % 3;  // edge i->j is opposite l, i->l opposite j
        poisson_rhs[lt[i]] -= 0.5 * (cot[l] * (p[j] - p[i]).dot(x) + cot[j] * (p[l] - p[i]).dot(x));
      }
    }
    gradient_ms = ms_since(t1);
  };
  const auto poisson_branch = [&] {
    const auto t1 = Clock::now();
    if (!cached.poisson_factor_current) {
      poisson_ok = factorize(cached.poisson_matrix, cached.poisson_factor, poisson_common.c);
      cached.poisson_factor_current = poisson_ok;
      poisson_factorized = true;
    }
    poisson_factor_ms = ms_since(t1);
  };
  if (config.parallel_factorization && !cached.poisson_factor_current) {
    tbb::parallel_invoke(heat_branch, poisson_branch);
  } else {
    heat_branch();
    poisson_branch();
  }
  stats.heat_factor_ms += heat_factor_ms;
  stats.poisson_factor_ms += poisson_factor_ms;
  stats.heat_solve_ms += heat_solve_ms;
  stats.gradient_ms += gradient_ms;
  stats.numeric_factorizations += heat_factorized + poisson_factorized;
  stats.reused_factorizations += !heat_factorized + !poisson_factorized;
  if (!heat_ok || !poisson_ok) return false;

  t0 = Clock::now();
  solve_in_place(cached.poisson_factor, poisson_rhs, poisson_ws, poisson_common.c);
  stats.poisson_solve_ms += ms_since(t0);

  // Distance = phi (0 on the pinned sources; exactly 0 there).
  for (std::uint32_t k = vbegin; k < vend; ++k) {
    const std::uint32_t v = component_vertices[k];
    double d = is_source[v] ? 0.0 : std::max(0.0, poisson_rhs[k - vbegin]);
    if (!std::isfinite(d) || d > config.max_distance_m) d = kInf;
    out.vertex_m[v] = d;
  }
  stats.solved_vertices += n;
  stats.solved_triangles += local_triangles.size();
  return true;
}

// Dijkstra over mesh edges into the domain vertices that no solve reached: those that only
// degenerate triangles connect to a solved component (seeded with the solved vertices of those
// triangles), and the components whose factorization failed (seeded with their sources).
void HeatGeodesics::Impl::fill_unsolved(const HeatGeodesicsConfig& config, Vertices vertices,
                                        Triangles triangles, bool restricted,
                                        GeodesicDistances& out, HeatGeodesicsStats& stats) {
  const auto solved = [&](std::uint32_t v) {
    const std::int32_t c = component_of[v];
    return c >= 0 && component_solved[c];
  };
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (std::uint32_t v : source_vertices)
    if (!solved(v)) heap.emplace(0.0, v);
  for (std::uint32_t t : degenerate)
    for (std::uint32_t v : triangles[t])
      if (solved(v) && std::isfinite(out.vertex_m[v])) heap.emplace(out.vertex_m[v], v);
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > out.vertex_m[v]) continue;
    const Eigen::Vector3d pv = position(vertices, v);
    for (std::uint32_t t : vertex_triangles.of(v)) {
      if (classify(vertices, triangles, t, restricted, stats) == kOutside) continue;
      for (std::uint32_t w : triangles[t]) {
        if (w == v || solved(w)) continue;
        const double nd = d + (position(vertices, w) - pv).norm();
        if (nd < out.vertex_m[w] && nd <= config.max_distance_m) {
          stats.filled_vertices += !std::isfinite(out.vertex_m[w]);
          out.vertex_m[w] = nd;
          heap.emplace(nd, w);
        }
      }
    }
  }
}

void HeatGeodesics::Impl::compute(const HeatGeodesicsConfig& config, Vertices vertices,
                                  Triangles triangles, std::span<const std::uint32_t> sources,
                                  GeodesicDistances& out, HeatGeodesicsStats& stats) {
  const auto t_start = Clock::now();
  stats = {};
  const std::size_t vertex_count = vertices.size(), triangle_count = triangles.size();

  if (!has_vertex_triangles || previous_vertex_count != vertex_count ||
      previous_triangles.size() != triangle_count ||
      std::memcmp(previous_triangles.data(), triangles.data(),
                  triangle_count * sizeof(triangles[0])) != 0) {
    vertex_triangles.build(vertex_count, triangles);
    previous_triangles.assign(triangles.begin(), triangles.end());
    previous_vertex_count = vertex_count;
    has_vertex_triangles = true;
  }
  out.vertex_m.assign(vertex_count, kInf);
  out.triangle_m.assign(triangle_count, kInf);
  is_source.assign(vertex_count, 0);
  source_vertices.clear();
  for (std::uint32_t s : sources) {
    for (std::uint32_t v : triangles[s]) {
      if (is_source[v]) continue;
      is_source[v] = 1;
      source_vertices.push_back(v);
      out.vertex_m[v] = 0.0;
    }
  }
  const bool restricted = std::isfinite(config.max_distance_m);
  if (restricted) {
    near_state.assign(vertex_count, kNearUnknown);
    std::vector<Eigen::Vector3d> points;
    points.reserve(source_vertices.size());
    for (std::uint32_t v : source_vertices) points.push_back(position(vertices, v));
    proximity.build(std::move(points), config.max_distance_m + config.domain_margin_m);
  }
  triangle_state.assign(triangle_count, kUnclassified);
  degenerate.clear();
  component_of.assign(vertex_count, -1);

  // Components: breadth-first from each source vertex not yet reached, over the domain's
  // non-degenerate triangles.
  std::uint32_t components = 0;
  for (std::uint32_t s : source_vertices) {
    if (component_of[s] >= 0) continue;
    const auto id = static_cast<std::int32_t>(components);
    queue.assign(1, s);
    component_of[s] = id;
    bool has_triangle = false;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      for (std::uint32_t t : vertex_triangles.of(queue[head])) {
        if (classify(vertices, triangles, t, restricted, stats) != kUsable) continue;
        triangle_state[t] = kAssigned;
        has_triangle = true;
        for (std::uint32_t w : triangles[t]) {
          if (component_of[w] >= 0) continue;
          component_of[w] = id;
          queue.push_back(w);
        }
      }
    }
    if (has_triangle) {
      ++components;
    } else {
      component_of[s] = -1;  // a source on degenerate triangles only: the fill reaches on
    }
  }
  // Each component's vertices in mesh order (so that an unchanged mesh gives the same matrix
  // pattern whatever the sources), and its triangles in mesh order.
  component_vertex_offsets.assign(components + 1, 0);
  for (std::int32_t c : component_of)
    if (c >= 0) ++component_vertex_offsets[c + 1];
  for (std::uint32_t c = 0; c < components; ++c)
    component_vertex_offsets[c + 1] += component_vertex_offsets[c];
  component_vertices.resize(component_vertex_offsets[components]);
  local_index.resize(vertex_count);
  {
    std::vector<std::uint32_t> fill(component_vertex_offsets.begin(),
                                    component_vertex_offsets.end() - 1);
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
      const std::int32_t c = component_of[v];
      if (c < 0) continue;
      const std::uint32_t k = fill[c]++;
      component_vertices[k] = v;
      local_index[v] = static_cast<std::int32_t>(k - component_vertex_offsets[c]);
    }
  }
  component_triangle_offsets.assign(components + 1, 0);
  for (std::uint32_t t = 0; t < triangle_count; ++t)
    if (triangle_state[t] == kAssigned)
      ++component_triangle_offsets[component_of[triangles[t][0]] + 1];
  for (std::uint32_t c = 0; c < components; ++c)
    component_triangle_offsets[c + 1] += component_triangle_offsets[c];
  component_triangles.resize(component_triangle_offsets[components]);
  {
    std::vector<std::uint32_t> fill(component_triangle_offsets.begin(),
                                    component_triangle_offsets.end() - 1);
    for (std::uint32_t t = 0; t < triangle_count; ++t)
      if (triangle_state[t] == kAssigned)
        component_triangles[fill[component_of[triangles[t][0]]]++] = t;
  }
  stats.components = components;
  stats.setup_ms = ms_since(t_start);

  component_solved.assign(components, 0);
  for (CachedComponent& cached : cache) cached.claimed = false;
  for (std::uint32_t c = 0; c < components; ++c) {
    const auto t0 = Clock::now();
    assemble(config, vertices, triangles, c);
    stats.assembly_ms += ms_since(t0);
    component_solved[c] = solve_component(config, vertices, triangles, c, out, stats);
    stats.failed_factorizations += !component_solved[c];
  }
  // Keep what this call used, free the rest.
  for (CachedComponent& cached : cache)
    if (!cached.claimed) free_component(cached);
  std::erase_if(cache, [](const CachedComponent& cached) { return !cached.claimed; });

  const auto t_output = Clock::now();
  fill_unsolved(config, vertices, triangles, restricted, out, stats);
  for (std::size_t t = 0; t < triangle_count; ++t) {
    const auto& tri = triangles[t];
    out.triangle_m[t] = (out.vertex_m[tri[0]] + out.vertex_m[tri[1]] + out.vertex_m[tri[2]]) / 3.0;
  }
  stats.output_ms = ms_since(t_output);
  stats.total_ms = ms_since(t_start);
}

HeatGeodesics::HeatGeodesics(HeatGeodesicsConfig config) : config_(config) {
  if (!(config_.time_step_factor > 0.0) || !std::isfinite(config_.time_step_factor))
    throw std::invalid_argument(
        "HeatGeodesicsConfig: time_step_factor must be positive and finite, got " +
        std::to_string(config_.time_step_factor));
  if (!(config_.max_distance_m > 0.0))
    throw std::invalid_argument("HeatGeodesicsConfig: max_distance_m must be positive, got " +
                                std::to_string(config_.max_distance_m));
  if (!(config_.domain_margin_m >= 0.0) || !std::isfinite(config_.domain_margin_m))
    throw std::invalid_argument(
        "HeatGeodesicsConfig: domain_margin_m must be non-negative and finite, got " +
        std::to_string(config_.domain_margin_m));
  impl_ = std::make_unique<Impl>(config_.supernodal);
}

HeatGeodesics::~HeatGeodesics() = default;

const GeodesicDistances& HeatGeodesics::compute(Vertices vertices_m, Triangles triangles,
                                                std::span<const std::uint32_t> source_triangles) {
  validate(vertices_m, triangles, source_triangles, "HeatGeodesics::compute");
  try {
    impl_->compute(config_, vertices_m, triangles, source_triangles, distances_, stats_);
  } catch (...) {
    // Out of memory or a CHOLMOD error half way: what is cached may be incomplete.
    clear_cache();
    throw;
  }
  return distances_;
}

const GeodesicDistances& HeatGeodesics::compute(const mapping::LabeledMesh& mesh,
                                                std::span<const std::uint32_t> source_triangles) {
  return compute(mesh.vertices_m, mesh.triangles, source_triangles);
}

void HeatGeodesics::clear_cache() {
  for (CachedComponent& cached : impl_->cache) impl_->free_component(cached);
  impl_->cache.clear();
  impl_->has_vertex_triangles = false;
}

std::vector<double> dijkstra_vertex_distances(Vertices vertices_m, Triangles triangles,
                                              std::span<const std::uint32_t> source_triangles,
                                              double max_distance_m) {
  validate(vertices_m, triangles, source_triangles, "dijkstra_vertex_distances");
  if (std::isnan(max_distance_m))
    throw std::invalid_argument("dijkstra_vertex_distances: max_distance_m is NaN");
  VertexTriangles vertex_triangles;
  vertex_triangles.build(vertices_m.size(), triangles);
  std::vector<double> distance(vertices_m.size(), kInf);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (std::uint32_t s : source_triangles) {
    for (std::uint32_t v : triangles[s]) {
      if (distance[v] == 0.0) continue;
      distance[v] = 0.0;
      heap.emplace(0.0, v);
    }
  }
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > distance[v]) continue;
    const Eigen::Vector3d pv = position(vertices_m, v);
    for (std::uint32_t t : vertex_triangles.of(v)) {
      for (std::uint32_t w : triangles[t]) {
        if (w == v) continue;
        const double nd = d + (position(vertices_m, w) - pv).norm();
        if (nd < distance[w] && nd <= max_distance_m) {
          distance[w] = nd;
          heap.emplace(nd, w);
        }
      }
    }
  }
  return distance;
}

}  // namespace vantage::object_modeling
