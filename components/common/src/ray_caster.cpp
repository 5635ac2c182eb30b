#include "vantage/common/ray_caster.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>

#include "vantage/common/pinhole_tiles.hpp"

namespace vantage {

namespace {

void error_callback(void*, RTCError code, const char* str) {
  // Embree errors are programming errors (bad buffers); they cannot be thrown through Embree's
  // C frames, so report them on stderr.
  std::fprintf(stderr, "vantage::sim: Embree error %d: %s\n", static_cast<int>(code),
               str ? str : "");
}

// The process-wide Embree device (Embree devices are thread-safe).
RTCDevice shared_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) throw std::runtime_error("Embree: rtcNewDevice failed");
    rtcSetDeviceErrorFunction(d, error_callback, nullptr);
    return d;
  }();
  return device;
}

struct PointQueryData {
  const float* vertices;
  const std::uint32_t* indices;
  Vec3f closest = Vec3f::Zero();
  std::uint32_t primitive = kNoHit;
  bool any = false;  // stop at the first triangle within the radius
};

bool point_query_callback(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<PointQueryData*>(args->userPtr);
  const std::uint32_t* t = data->indices + 3 * args->primID;
  auto vertex = [&](std::uint32_t i) {
    return Vec3f(data->vertices[3 * i], data->vertices[3 * i + 1], data->vertices[3 * i + 2]);
  };
  const Vec3f p(args->query->x, args->query->y, args->query->z);
  const Vec3f q = closest_point_on_triangle(p, vertex(t[0]), vertex(t[1]), vertex(t[2]));
  const float d = (q - p).norm();
  if (d <= args->query->radius) {
    data->closest = q;
    data->primitive = args->primID;
    args->query->radius = data->any ? 0.0f : d;
    return true;
  }
  return false;
}

}  // namespace

struct RayCaster::Impl {
  RTCScene scene = nullptr;
  RTCGeometry geometry = nullptr;
  ~Impl() {
    if (geometry) rtcReleaseGeometry(geometry);
    if (scene) rtcReleaseScene(scene);
  }
};

RayCaster::RayCaster() : impl_(std::make_unique<Impl>()) {
  impl_->scene = rtcNewScene(shared_device());
  // Default flags: Embree's triangle test is watertight without RTC_SCENE_FLAG_ROBUST (no ray
  // escaped a closed SIMENV2 room in 9.2e7 random rays), and ROBUST costs ~30 % throughput.
  rtcCommitScene(impl_->scene);
}

RayCaster::RayCaster(std::span<const Vec3> vertices, std::span<const Triangle> triangles)
    : RayCaster() {
  set_mesh(vertices, triangles);
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

void RayCaster::set_mesh(std::span<const Vec3> vertices, std::span<const Triangle> triangles) {
  const auto nv = static_cast<std::int64_t>(vertices.size());
  for (const Triangle& t : triangles) {
    if ((t.array() < 0).any() || (t.array().cast<std::int64_t>() >= nv).any()) {
      throw std::invalid_argument("RayCaster::set_mesh: vertex index out of range");
    }
  }
  assign(vertices, triangles);
}

void RayCaster::set_mesh(std::span<const Vec3f> vertices,
                         std::span<const std::array<std::uint32_t, 3>> triangles) {
  for (const auto& t : triangles) {
    if (t[0] >= vertices.size() || t[1] >= vertices.size() || t[2] >= vertices.size()) {
      throw std::invalid_argument("RayCaster::set_mesh: vertex index out of range");
    }
  }
  assign(vertices, triangles);
}

template <class VertexSpan, class TriangleSpan>
void RayCaster::assign(const VertexSpan& vertices, const TriangleSpan& triangles) {
  const bool same_capacity =
      impl_->geometry && vertices.size() == vertex_count_ && triangles.size() == triangle_count_;
  vertices_.resize(3 * vertices.size() + 1);  // +1: Embree reads 16 bytes per vertex
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertices_[3 * i + k] = static_cast<float>(vertices[i][k]);
  }
  vertices_.back() = 0.0f;
  triangles_.resize(3 * triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) triangles_[3 * i + k] = static_cast<std::uint32_t>(triangles[i][k]);
  }
  vertex_count_ = vertices.size();
  triangle_count_ = triangles.size();
  if (same_capacity) {
    // Shared buffers point at the (possibly reallocated) vectors: re-share and re-commit.
    rtcSetSharedGeometryBuffer(impl_->geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               vertices_.data(), 0, 3 * sizeof(float), vertex_count_);
    rtcSetSharedGeometryBuffer(impl_->geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               triangles_.data(), 0, 3 * sizeof(std::uint32_t), triangle_count_);
    rtcCommitGeometry(impl_->geometry);
    rtcCommitScene(impl_->scene);
    return;
  }
  if (impl_->geometry) {
    rtcDetachGeometry(impl_->scene, 0);
    rtcReleaseGeometry(impl_->geometry);
    impl_->geometry = nullptr;
  }
  if (triangle_count_ > 0) {
    RTCGeometry g = rtcNewGeometry(shared_device(), RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices_.data(), 0,
                               3 * sizeof(float), vertex_count_);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, triangles_.data(), 0,
                               3 * sizeof(std::uint32_t), triangle_count_);
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_MEDIUM);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(impl_->scene, g, 0);
    impl_->geometry = g;
  }
  rtcCommitScene(impl_->scene);
}

void RayCaster::update_vertices(std::span<const Vec3> vertices) {
  if (vertices.size() != vertex_count_) {
    throw std::invalid_argument("RayCaster::update_vertices: vertex count " +
                                std::to_string(vertices.size()) +
                                " != " + std::to_string(vertex_count_));
  }
  if (!impl_->geometry) return;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertices_[3 * i + k] = static_cast<float>(vertices[i][k]);
  }
  rtcUpdateGeometryBuffer(impl_->geometry, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(impl_->geometry);
  rtcCommitScene(impl_->scene);
}

void* RayCaster::embree_scene() const {
  return impl_->scene;
}

RayHit RayCaster::intersect(const Vec3& origin, const Vec3& dir, double t_min, double t_max) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(dir.x());
  rh.ray.dir_y = static_cast<float>(dir.y());
  rh.ray.dir_z = static_cast<float>(dir.z());
  rh.ray.tnear = static_cast<float>(t_min);
  rh.ray.tfar =
      std::isfinite(t_max) ? static_cast<float>(t_max) : std::numeric_limits<float>::infinity();
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  RayHit hit;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.t = rh.ray.tfar;
    hit.primitive = rh.hit.primID;
    hit.normal = Vec3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  }
  return hit;
}

bool RayCaster::occluded(const Vec3& origin, const Vec3& dir, double t_min, double t_max) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = static_cast<float>(origin.x());
  ray.org_y = static_cast<float>(origin.y());
  ray.org_z = static_cast<float>(origin.z());
  ray.dir_x = static_cast<float>(dir.x());
  ray.dir_y = static_cast<float>(dir.y());
  ray.dir_z = static_cast<float>(dir.z());
  ray.tnear = static_cast<float>(t_min);
  ray.tfar =
      std::isfinite(t_max) ? static_cast<float>(t_max) : std::numeric_limits<float>::infinity();
  ray.time = 0.0f;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(impl_->scene, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

void RayCaster::intersect16(const RayPacket16& rays, HitPacket16& hits, bool coherent) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (coherent) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  for (int i = 0; i < 16; ++i) {
    rh.ray.org_x[i] = rays.org_x[i];
    rh.ray.org_y[i] = rays.org_y[i];
    rh.ray.org_z[i] = rays.org_z[i];
    rh.ray.dir_x[i] = rays.dir_x[i];
    rh.ray.dir_y[i] = rays.dir_y[i];
    rh.ray.dir_z[i] = rays.dir_z[i];
    rh.ray.tnear[i] = rays.t_min[i];
    rh.ray.tfar[i] = rays.t_max[i];
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = static_cast<unsigned>(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(rays.valid.data(), impl_->scene, &context, &rh);
  for (int i = 0; i < 16; ++i) {
    const bool hit = rays.valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    hits.t[i] = hit ? rh.ray.tfar[i] : std::numeric_limits<float>::infinity();
    hits.primitive[i] = hit ? rh.hit.primID[i] : kNoHit;
    hits.normal_x[i] = hit ? rh.hit.Ng_x[i] : 0.0f;
    hits.normal_y[i] = hit ? rh.hit.Ng_y[i] : 0.0f;
    hits.normal_z[i] = hit ? rh.hit.Ng_z[i] : 0.0f;
  }
}

namespace {

// The nearest triangle within radius_m of p (any triangle within it when `any`), by an Embree
// point query on `scene`.
PointQueryData query_point(RTCScene scene, const float* vertices, const std::uint32_t* indices,
                           const Vec3& p, double radius_m, bool any) {
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  query.radius = static_cast<float>(radius_m);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  PointQueryData data{vertices, indices};
  data.any = any;
  rtcPointQuery(scene, &query, &context, point_query_callback, &data);
  return data;
}

}  // namespace

std::optional<RayCaster::ClosestPoint> RayCaster::closest_point(const Vec3& p,
                                                                double max_distance_m) const {
  if (empty()) return std::nullopt;
  const PointQueryData data =
      query_point(impl_->scene, vertices_.data(), triangles_.data(), p, max_distance_m, false);
  if (data.primitive == kNoHit) return std::nullopt;
  const Vec3 q = data.closest.cast<double>();
  return ClosestPoint{q, (q - p).norm(), data.primitive};
}

bool RayCaster::any_within(const Vec3& p, double radius_m) const {
  if (empty()) return false;
  return query_point(impl_->scene, vertices_.data(), triangles_.data(), p, radius_m, true)
             .primitive != kNoHit;
}

void RayCaster::render(const Isometry3& T_W_C, const CameraIntrinsics& intrinsics, double max_z_m,
                       ImageHits& out, bool parallel) const {
  const std::size_t n = intrinsics.pixel_count();
  out.width_px = intrinsics.width_px;
  out.height_px = intrinsics.height_px;
  if (out.z_m.size() != n) out.z_m.resize(n);
  if (out.primitive.size() != n) out.primitive.resize(n);
  detail::for_each_pixel_hit(*this, T_W_C, intrinsics, static_cast<float>(max_z_m), parallel,
                             [&](std::size_t index, float z, std::uint32_t primitive, float, float,
                                 float, float, float, float) {
                               out.z_m[index] = primitive == kNoHit ? 0.0f : z;
                               out.primitive[index] = primitive;
                             });
}

}  // namespace vantage
