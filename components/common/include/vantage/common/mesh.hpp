// Indexed triangle meshes and the mesh file formats that scenes load (OBJ, PLY ASCII/binary).
// Thread safety: plain values; the loaders are reentrant.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/common/input_error.hpp"

namespace vantage {

using Triangle = Eigen::Vector3i;  // vertex indices, counter-clockwise seen from the outside

// An indexed triangle mesh. Units and frame are the owner's (scene meshes: metres, world frame).
// Triangles wind counter-clockwise around their outward normal.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;

  std::size_t triangle_count() const { return triangles.size(); }
  // Appends `other` transformed by p' = T * (scale * p).
  void append(const TriangleMesh& other, const Isometry3& T = Isometry3::Identity(),
              double scale = 1.0);
  // Axis-aligned bounds of the vertices (a zero box at the origin when empty).
  Aabb bounds() const;
  // Unit normal and area (m^2) of triangle i; a degenerate triangle has area 0 and normal 0.
  Vec3 normal(std::size_t i) const;
  double area(std::size_t i) const;
  double total_area() const;
};

// Thrown by the mesh loaders; the message names the file and what is wrong with it.
class MeshError : public InputError {
 public:
  using InputError::InputError;
};

// Primitive tessellations in their own frame (metres). Closed, outward-facing.
// Box: full extents `size`, centred at the origin.
TriangleMesh make_box(const Vec3& size_m);
// Inward-facing box (a room seen from inside), full extents `size`, centred at the origin.
TriangleMesh make_inward_box(const Vec3& size_m);
// Cylinder along z, centred at the origin (z in [-h/2, h/2]); `segments` around the axis.
TriangleMesh make_cylinder(double radius_m, double height_m, int segments = 48);
// UV sphere centred at the origin; the poles are vertices at z = +-r.
TriangleMesh make_sphere(double radius_m, int rings = 24, int segments = 48);

// Loads an OBJ (tinyobjloader; faces are triangulated) or a PLY (ASCII, binary little- or
// big-endian; polygons are fan-triangulated) by extension (.obj / .ply, case-insensitive).
// Throws MeshError "<file>: <reason>" when the file is missing, unreadable, malformed, or has
// no triangles or an index out of range.
TriangleMesh load_mesh_file(const std::filesystem::path& file);
TriangleMesh load_obj(const std::filesystem::path& file);
TriangleMesh load_ply(const std::filesystem::path& file);

// Writes a PLY (binary little-endian when `binary`, else ASCII) with float vertices and
// uchar-count int-index faces; atomically (vantage::write_file_atomically). Throws on I/O error.
void write_ply(const std::filesystem::path& file, const TriangleMesh& mesh, bool binary);

// The point of triangle (a, b, c) closest to p, by Voronoi regions (Ericson, Real-Time
// Collision Detection, 5.1.5). V is an Eigen 3-vector of float or double.
template <class V>
V closest_point_on_triangle(const V& p, const V& a, const V& b, const V& c) {
  using S = typename V::Scalar;
  const V ab = b - a, ac = c - a, ap = p - a;
  const S d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const V bp = p - b;
  const S d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const S vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const V cp = p - c;
  const S d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const S vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const S va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const S denom = S(1) / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace vantage
