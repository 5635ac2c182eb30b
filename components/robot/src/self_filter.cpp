#include "vantage/robot/self_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vantage::robot {

TriangleMesh make_link_shape_mesh(const LinkShape& shape) {
  TriangleMesh local;
  switch (shape.kind) {
    case LinkShape::Kind::kSphere:
      local = make_sphere(shape.size_m.x(), 12, 24);
      break;
    case LinkShape::Kind::kCylinder:
      local = make_cylinder(shape.size_m.x(), shape.size_m.y(), 24);
      break;
    case LinkShape::Kind::kBox:
      local = make_box(shape.size_m);
      break;
  }
  TriangleMesh out;
  out.append(local, shape.T_L_S);
  return out;
}

LinkMeshes::LinkMeshes(const SerialChain& chain) {
  auto add_link = [this](int link, const std::vector<LinkShape>& visual,
                         const std::vector<LinkShape>& collision) {
    for (const LinkShape& shape : visual.empty() ? collision : visual) {
      const TriangleMesh m = make_link_shape_mesh(shape);
      const int base = static_cast<int>(vertices_L_.size());
      vertices_L_.insert(vertices_L_.end(), m.vertices.begin(), m.vertices.end());
      vertex_link_.insert(vertex_link_.end(), m.vertices.size(), link);
      for (const Triangle& t : m.triangles) triangles_.push_back(t + Triangle::Constant(base));
    }
  };
  add_link(0, chain.base_visual, chain.base_collision);
  for (int i = 0; i < chain.dof(); ++i) {
    add_link(i + 1, chain.joints[i].visual, chain.joints[i].collision);
  }
}

void LinkMeshes::vertices_at(std::span<const Isometry3> T_W_L, std::vector<Vec3>& out) const {
  out.resize(vertices_L_.size());
  for (std::size_t v = 0; v < vertices_L_.size(); ++v) {
    const std::size_t link = static_cast<std::size_t>(vertex_link_[v]);
    if (link >= T_W_L.size()) {
      throw std::invalid_argument("LinkMeshes: fewer link poses than links");
    }
    out[v] = T_W_L[link] * vertices_L_[v];
  }
}

SelfFilterStats filter_robot_pixels(std::span<const CollisionSphere> spheres, double margin_m,
                                    DepthFrame& frame) {
  SelfFilterStats stats;
  const CameraIntrinsics& K = frame.intrinsics;
  const Isometry3 T_C_W = frame.T_W_C.inverse();
  const int w = K.width_px, h = K.height_px;
  for (const CollisionSphere& s : spheres) {
    const Vec3 c = T_C_W * s.center_W;  // optical frame: z forward
    const double r = s.radius_m;
    if (c.squaredNorm() <= r * r) continue;  // the camera is inside it
    if (c.z() + r <= 0.0) continue;          // behind the camera
    // Pixel bounds of the sphere's image: its projection where it lies in front, else the whole
    // width/height (a sphere reaching behind the image plane).
    int u0 = 0, u1 = w - 1, v0 = 0, v1 = h - 1;
    if (c.z() - r > 1e-6) {
      const double zn = c.z() - r;
      const double ux0 = K.fx_px * (c.x() - r) / (c.x() - r < 0 ? zn : c.z() + r) + K.cx_px;
      const double ux1 = K.fx_px * (c.x() + r) / (c.x() + r > 0 ? zn : c.z() + r) + K.cx_px;
      const double vy0 = K.fy_px * (c.y() - r) / (c.y() - r < 0 ? zn : c.z() + r) + K.cy_px;
      const double vy1 = K.fy_px * (c.y() + r) / (c.y() + r > 0 ? zn : c.z() + r) + K.cy_px;
      u0 = std::max(0, static_cast<int>(std::floor(ux0)));
      u1 = std::min(w - 1, static_cast<int>(std::ceil(ux1)));
      v0 = std::max(0, static_cast<int>(std::floor(vy0)));
      v1 = std::min(h - 1, static_cast<int>(std::ceil(vy1)));
    }
    const double cc = c.squaredNorm() - r * r;
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        float& z = frame.depth_m[static_cast<std::size_t>(v) * w + u];
        if (z <= 0.0f) continue;
        // Ray z * d with d = ((u - cx) / fx, (v - cy) / fy, 1): the z-depth where it enters.
        const Vec3 d((u - K.cx_px) / K.fx_px, (v - K.cy_px) / K.fy_px, 1.0);
        const double dd = d.squaredNorm(), dc = d.dot(c);
        const double disc = dc * dc - dd * cc;
        if (disc < 0.0) continue;
        // The camera is outside the sphere: both crossings lie on one side of it.
        const double z_enter = (dc - std::sqrt(disc)) / dd;
        if (z_enter <= 0.0) continue;
        if (z >= z_enter - margin_m) {
          z = 0.0f;
          ++stats.pixels_dropped;
        }
      }
    }
  }
  return stats;
}

}  // namespace vantage::robot
