#include "vantage/common/mesh.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>

#include "vantage/common/file_io.hpp"

namespace vantage {

void TriangleMesh::append(const TriangleMesh& other, const Isometry3& T, double scale) {
  const int offset = static_cast<int>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const Vec3& v : other.vertices) vertices.push_back(T * (scale * v));
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const Triangle& t : other.triangles) triangles.push_back(t.array() + offset);
}

Aabb TriangleMesh::bounds() const {
  Aabb box;
  if (vertices.empty()) return box;
  box.min_m = box.max_m = vertices.front();
  for (const Vec3& v : vertices) {
    box.min_m = box.min_m.cwiseMin(v);
    box.max_m = box.max_m.cwiseMax(v);
  }
  return box;
}

Vec3 TriangleMesh::normal(std::size_t i) const {
  const Triangle& t = triangles[i];
  const Vec3 n = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

double TriangleMesh::area(std::size_t i) const {
  const Triangle& t = triangles[i];
  return 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
}

double TriangleMesh::total_area() const {
  double a = 0.0;
  for (std::size_t i = 0; i < triangles.size(); ++i) a += area(i);
  return a;
}

namespace {

// Adds quad (a, b, c, d), counter-clockwise seen from the side it faces.
void add_quad(TriangleMesh& m, int a, int b, int c, int d) {
  m.triangles.emplace_back(a, b, c);
  m.triangles.emplace_back(a, c, d);
}

TriangleMesh box_mesh(const Vec3& size_m, bool inward) {
  TriangleMesh m;
  const Vec3 h = 0.5 * size_m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                            (i & 4) ? h.z() : -h.z());
  }
  // Outward counter-clockwise faces: -x, +x, -y, +y, -z, +z.
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    if (inward) {
      add_quad(m, f[0], f[3], f[2], f[1]);
    } else {
      add_quad(m, f[0], f[1], f[2], f[3]);
    }
  }
  return m;
}

}  // namespace

TriangleMesh make_box(const Vec3& size_m) {
  return box_mesh(size_m, false);
}
TriangleMesh make_inward_box(const Vec3& size_m) {
  return box_mesh(size_m, true);
}

TriangleMesh make_cylinder(double radius_m, double height_m, int segments) {
  TriangleMesh m;
  const double hz = 0.5 * height_m;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    const double x = radius_m * std::cos(a), y = radius_m * std::sin(a);
    m.vertices.emplace_back(x, y, -hz);
    m.vertices.emplace_back(x, y, hz);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -hz);
  m.vertices.emplace_back(0, 0, hz);
  const int top = bottom + 1;
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    add_quad(m, 2 * i, 2 * j, 2 * j + 1, 2 * i + 1);
    m.triangles.emplace_back(bottom, 2 * j, 2 * i);
    m.triangles.emplace_back(top, 2 * i + 1, 2 * j + 1);
  }
  return m;
}

TriangleMesh make_sphere(double radius_m, int rings, int segments) {
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, -radius_m);  // south pole
  for (int r = 1; r < rings; ++r) {
    const double polar = std::numbers::pi * r / rings;  // from the south pole
    const double z = -radius_m * std::cos(polar), rho = radius_m * std::sin(polar);
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * std::numbers::pi * s / segments;
      m.vertices.emplace_back(rho * std::cos(a), rho * std::sin(a), z);
    }
  }
  const int north = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, radius_m);
  auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    m.triangles.emplace_back(0, ring(1, s + 1), ring(1, s));
    m.triangles.emplace_back(north, ring(rings - 1, s), ring(rings - 1, s + 1));
  }
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      add_quad(m, ring(r, s), ring(r, s + 1), ring(r + 1, s + 1), ring(r + 1, s));
    }
  }
  return m;
}

namespace {

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

[[noreturn]] void mesh_fail(const std::filesystem::path& file, const std::string& why) {
  throw MeshError(file.string() + ": " + why);
}

void check_mesh(const std::filesystem::path& file, const TriangleMesh& m) {
  if (m.triangles.empty()) mesh_fail(file, "no triangles");
  const int n = static_cast<int>(m.vertices.size());
  for (const Triangle& t : m.triangles) {
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      mesh_fail(file, "vertex index out of range");
    }
  }
  for (const Vec3& v : m.vertices) {
    if (!v.allFinite()) mesh_fail(file, "non-finite vertex coordinate");
  }
}

void add_polygon(TriangleMesh& m, const std::vector<int>& poly) {
  for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
    m.triangles.emplace_back(poly[0], poly[k], poly[k + 1]);
  }
}

}  // namespace

TriangleMesh load_obj(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) mesh_fail(file, "cannot read: no such file");
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  config.mtl_search_path = file.parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(file.string(), config)) {
    std::string why = reader.Error();
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    std::replace(why.begin(), why.end(), '\n', ' ');
    mesh_fail(file, "cannot parse OBJ: " + (why.empty() ? std::string("unknown error") : why));
  }
  TriangleMesh m;
  const auto& attrib = reader.GetAttrib();
  for (std::size_t i = 0; i + 2 < attrib.vertices.size(); i += 3) {
    m.vertices.emplace_back(attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2]);
  }
  for (const auto& shape : reader.GetShapes()) {
    std::size_t offset = 0;
    for (const auto fv : shape.mesh.num_face_vertices) {
      std::vector<int> poly;
      for (std::size_t k = 0; k < fv; ++k)
        poly.push_back(shape.mesh.indices[offset + k].vertex_index);
      offset += fv;
      add_polygon(m, poly);
    }
  }
  check_mesh(file, m);
  return m;
}

namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ply_type(const std::string& name, PlyType& t) {
  static const std::pair<const char*, PlyType> table[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [n, v] : table) {
    if (name == n) {
      t = v;
      return true;
    }
  }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

class PlyBody {
 public:
  PlyBody(const std::filesystem::path& file, const std::string& bytes, std::size_t pos,
          PlyFormat format)
      : file_(file), bytes_(bytes), pos_(pos), format_(format), text_(bytes.substr(pos)) {}

  double read(PlyType t) {
    if (format_ == PlyFormat::kAscii) {
      double v;
      if (!(text_ >> v)) mesh_fail(file_, "truncated or malformed PLY data");
      return v;
    }
    const std::size_t n = ply_size(t);
    if (pos_ + n > bytes_.size()) mesh_fail(file_, "truncated PLY data");
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    const bool swap =
        (format_ == PlyFormat::kBinaryBig) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(b, b + n);
    switch (t) {
      case PlyType::kInt8:
        return static_cast<std::int8_t>(b[0]);
      case PlyType::kUint8:
        return b[0];
      case PlyType::kInt16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::kUint16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::kInt32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::kUint32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::kFloat32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::kFloat64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0.0;
  }

 private:
  const std::filesystem::path& file_;
  const std::string& bytes_;
  std::size_t pos_;
  PlyFormat format_;
  std::istringstream text_;
};

}  // namespace

TriangleMesh load_ply(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) mesh_fail(file, "cannot read: no such file");
  std::string bytes;
  try {
    bytes = read_file(file);
  } catch (const std::exception& e) {
    throw MeshError(e.what());
  }
  // Header: lines up to "end_header".
  std::size_t pos = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= bytes.size()) return false;
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    line = bytes.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = std::min(bytes.size(), end + 1);
    return true;
  };
  std::string line;
  if (!next_line(line) || line != "ply") mesh_fail(file, "not a PLY file (no 'ply' magic)");
  PlyFormat format = PlyFormat::kAscii;
  bool have_format = false, have_end = false;
  std::vector<PlyElement> elements;
  while (next_line(line)) {
    std::istringstream in(line);
    std::string word;
    in >> word;
    if (word.empty() || word == "comment" || word == "obj_info") continue;
    if (word == "end_header") {
      have_end = true;
      break;
    }
    if (word == "format") {
      std::string f;
      in >> f;
      if (f == "ascii")
        format = PlyFormat::kAscii;
      else if (f == "binary_little_endian")
        format = PlyFormat::kBinaryLittle;
      else if (f == "binary_big_endian")
        format = PlyFormat::kBinaryBig;
      else
        mesh_fail(file, "unknown PLY format '" + f + "'");
      have_format = true;
    } else if (word == "element") {
      PlyElement e;
      long long count = -1;
      in >> e.name >> count;
      if (!in || count < 0) mesh_fail(file, "malformed PLY element line '" + line + "'");
      e.count = static_cast<std::size_t>(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) mesh_fail(file, "PLY property before any element");
      PlyProperty p;
      std::string type;
      in >> type;
      if (type == "list") {
        std::string ct, it;
        in >> ct >> it >> p.name;
        p.is_list = true;
        if (!ply_type(ct, p.count_type) || !ply_type(it, p.type)) {
          mesh_fail(file, "unknown PLY list type in '" + line + "'");
        }
      } else {
        in >> p.name;
        if (!ply_type(type, p.type)) mesh_fail(file, "unknown PLY type '" + type + "'");
      }
      if (p.name.empty()) mesh_fail(file, "malformed PLY property line '" + line + "'");
      elements.back().properties.push_back(p);
    } else {
      mesh_fail(file, "unexpected PLY header line '" + line + "'");
    }
  }
  if (!have_format || !have_end) mesh_fail(file, "incomplete PLY header");

  TriangleMesh m;
  PlyBody body(file, bytes, pos, format);
  std::vector<int> poly;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const auto& name = e.properties[k].name;
      if (name == "x") ix = static_cast<int>(k);
      if (name == "y") iy = static_cast<int>(k);
      if (name == "z") iz = static_cast<int>(k);
      if (e.properties[k].is_list && (name == "vertex_indices" || name == "vertex_index")) {
        iface = static_cast<int>(k);
      }
    }
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0)) mesh_fail(file, "PLY vertex without x, y, z");
    if (is_face && iface < 0) mesh_fail(file, "PLY face without vertex_indices");
    for (std::size_t i = 0; i < e.count; ++i) {
      Vec3 v = Vec3::Zero();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (p.is_list) {
          const double n = body.read(p.count_type);
          if (n < 0 || n > 1e6) mesh_fail(file, "malformed PLY list count");
          poly.clear();
          for (int j = 0; j < static_cast<int>(n); ++j) {
            // A float list or a huge value must not reach the int conversion (undefined).
            const double index = body.read(p.type);
            if (!(index >= 0.0 && index <= 2147483647.0))
              mesh_fail(file, "PLY vertex index out of range");
            poly.push_back(static_cast<int>(index));
          }
          if (is_face && static_cast<int>(k) == iface) {
            if (poly.size() < 3) mesh_fail(file, "PLY face with fewer than 3 vertices");
            add_polygon(m, poly);
          }
        } else {
          const double value = body.read(p.type);
          if (is_vertex) {
            if (static_cast<int>(k) == ix) v.x() = value;
            if (static_cast<int>(k) == iy) v.y() = value;
            if (static_cast<int>(k) == iz) v.z() = value;
          }
        }
      }
      if (is_vertex) m.vertices.push_back(v);
    }
  }
  check_mesh(file, m);
  return m;
}

TriangleMesh load_mesh_file(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  if (ext == ".obj") return load_obj(file);
  if (ext == ".ply") return load_ply(file);
  mesh_fail(file, "unsupported mesh format '" + ext + "' (expected .obj or .ply)");
}

void write_ply(const std::filesystem::path& file, const TriangleMesh& mesh, bool binary) {
  std::ostringstream out;
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
      << "comment written by vantage::sim\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.triangles.size() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
  std::string data = out.str();
  auto put = [&](const auto& value) {
    char b[sizeof(value)];
    std::memcpy(b, &value, sizeof(value));
    if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(value));
    data.append(b, sizeof(value));
  };
  if (binary) {
    for (const Vec3& v : mesh.vertices) {
      put(static_cast<float>(v.x()));
      put(static_cast<float>(v.y()));
      put(static_cast<float>(v.z()));
    }
    for (const Triangle& t : mesh.triangles) {
      put(static_cast<std::uint8_t>(3));
      put(static_cast<std::int32_t>(t[0]));
      put(static_cast<std::int32_t>(t[1]));
      put(static_cast<std::int32_t>(t[2]));
    }
  } else {
    std::ostringstream body;
    body.precision(9);
    for (const Vec3& v : mesh.vertices) body << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const Triangle& t : mesh.triangles)
      body << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    data += body.str();
  }
  write_file_atomically(file, data);
}

}  // namespace vantage
