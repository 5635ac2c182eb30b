// RayCaster: an Embree scene built from one indexed triangle mesh, for the depth camera, the
// ground truth and any component that must render or query a mesh (e.g. view selection's
// info-gain valuation renders the map's labeled mesh from many candidate poses).
//
// Primitive ids are triangle indices into the mesh given to set_mesh(), so a caller keeps its
// own per-triangle labels (object id, surface/frontier) in a parallel array.
//
// Thread safety: the const queries may run concurrently from any number of threads; set_mesh()
// and update_vertices() must not run concurrently with anything else on the same caster.
// Units: metres, in whatever frame the vertices are given (world for scenes).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/common/geometry.hpp"
#include "vantage/common/mesh.hpp"

namespace vantage {

using Vec3f = Eigen::Vector3f;

inline constexpr std::uint32_t kNoHit = std::numeric_limits<std::uint32_t>::max();

struct RayHit {
  float t = std::numeric_limits<float>::infinity();  // ray parameter (m when |dir| = 1)
  std::uint32_t primitive = kNoHit;                  // triangle index, kNoHit on a miss
  Vec3f normal = Vec3f::Zero();  // unit geometric normal (triangle winding), 0 on a miss
  bool hit() const { return primitive != kNoHit; }
};

// 16 rays for a packet query, structure of arrays, 64-byte aligned as Embree requires.
// Rays with valid[i] == 0 are skipped. Directions need not be unit: t is in units of |dir|.
struct alignas(64) RayPacket16 {
  std::array<float, 16> org_x, org_y, org_z;
  std::array<float, 16> dir_x, dir_y, dir_z;
  std::array<float, 16> t_min, t_max;
  std::array<std::int32_t, 16> valid;  // -1 valid, 0 invalid
};
struct alignas(64) HitPacket16 {
  std::array<float, 16> t;                             // +inf on a miss
  std::array<std::uint32_t, 16> primitive;             // kNoHit on a miss
  std::array<float, 16> normal_x, normal_y, normal_z;  // unnormalized geometric normal
};

// Per-pixel result of rendering a mesh through a pinhole camera.
struct ImageHits {
  int width_px = 0;
  int height_px = 0;
  std::vector<float> z_m;                // z-depth (optical frame) of the first hit, 0 on a miss
  std::vector<std::uint32_t> primitive;  // first hit triangle, kNoHit on a miss
};

class RayCaster {
 public:
  // An empty caster (every query misses). The Embree device is shared by the process.
  RayCaster();
  RayCaster(std::span<const Vec3> vertices, std::span<const Triangle> triangles);
  explicit RayCaster(const TriangleMesh& mesh) : RayCaster(mesh.vertices, mesh.triangles) {}
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Replaces the geometry and commits the BVH (5-20 ms for ~10^5 triangles). Reuses the
  // geometry buffers when the counts fit their capacity. Throws std::invalid_argument on an
  // index out of range.
  void set_mesh(std::span<const Vec3> vertices, std::span<const Triangle> triangles);
  void set_mesh(const TriangleMesh& mesh) { set_mesh(mesh.vertices, mesh.triangles); }
  // The same from float vertices and unsigned index triples (a map's labeled mesh:
  // set_mesh(mesh.vertices_m, mesh.triangles)).
  void set_mesh(std::span<const Vec3f> vertices,
                std::span<const std::array<std::uint32_t, 3>> triangles);
  // Moves the vertices of the current mesh (same count, same triangles) and re-commits (a BVH
  // refit-quality rebuild, about 1 ms). Throws std::invalid_argument on a count mismatch.
  void update_vertices(std::span<const Vec3> vertices);

  std::size_t triangle_count() const { return triangle_count_; }
  std::size_t vertex_count() const { return vertex_count_; }
  bool empty() const { return triangle_count_ == 0; }

  // First hit along origin + t * dir, t in [t_min, t_max].
  RayHit intersect(const Vec3& origin, const Vec3& dir, double t_min = 0.0,
                   double t_max = std::numeric_limits<double>::infinity()) const;
  // Whether anything lies on origin + t * dir, t in [t_min, t_max] (cheaper than intersect).
  bool occluded(const Vec3& origin, const Vec3& dir, double t_min, double t_max) const;
  // 16-ray packet query; `coherent` hints rays with similar origins and directions.
  void intersect16(const RayPacket16& rays, HitPacket16& hits, bool coherent = true) const;

  // Closest point of the mesh within max_distance_m of p; nullopt when none is that close.
  struct ClosestPoint {
    Vec3 point;
    double distance_m;
    std::uint32_t primitive;
  };
  std::optional<ClosestPoint> closest_point(const Vec3& p, double max_distance_m) const;
  // Whether any triangle comes within radius_m of p (a sphere collision test).
  bool any_within(const Vec3& p, double radius_m) const;

  // Renders the mesh through a pinhole camera at optical pose T_W_C (x right, y down, z
  // forward), first hits with z-depth in (0, max_z_m]; intrinsics' range limits are not
  // applied. 4x4-pixel packets (rtcIntersect16, coherent); `parallel` spreads tiles over the
  // TBB arena of the caller. Reuses out's buffers when the size is unchanged.
  void render(const Isometry3& T_W_C, const CameraIntrinsics& intrinsics, double max_z_m,
              ImageHits& out, bool parallel = true) const;

  // Vertex and index data as given to Embree (float xyz, uint32 triples), for callbacks.
  const float* vertex_data() const { return vertices_.data(); }
  const std::uint32_t* index_data() const { return triangles_.data(); }
  void* embree_scene() const;  // RTCScene, for callers that need raw Embree queries

 private:
  template <class VertexSpan, class TriangleSpan>
  void assign(const VertexSpan& vertices, const TriangleSpan& triangles);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<float> vertices_;  // xyz per vertex, padded by one float (Embree reads 16 bytes)
  std::vector<std::uint32_t> triangles_;  // (a, b, c) per triangle
  std::size_t vertex_count_ = 0;
  std::size_t triangle_count_ = 0;
};

}  // namespace vantage
