#include "vantage/sim/scene.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "vantage/common/yaml_reader.hpp"

namespace vantage::sim {

const char* shape_name(Shape shape) {
  switch (shape) {
    case Shape::kBox:
      return "box";
    case Shape::kCylinder:
      return "cylinder";
    case Shape::kSphere:
      return "sphere";
    case Shape::kMesh:
      return "mesh";
    case Shape::kRoomWalls:
      return "room_walls";
    case Shape::kRoomFloor:
      return "room_floor";
    case Shape::kRoomCeiling:
      return "room_ceiling";
  }
  return "?";
}

namespace {

// Möller-Trumbore: whether the ray o + t d (t > 0) crosses triangle (a, b, c).
bool ray_crosses(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-15) return false;
  const double inv = 1.0 / det;
  const Vec3 s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  return e2.dot(q) * inv > 0.0;
}

}  // namespace

bool SceneObject::contains(const Vec3& p_W, double margin_m) const {
  if (is_room()) return false;
  const Vec3 p = T_W_O.inverse() * p_W;  // object frame
  switch (shape) {
    case Shape::kBox:
      return ((0.5 * size_m).array() - p.cwiseAbs().array() > margin_m).all();
    case Shape::kCylinder:
      return radius_m - p.head<2>().norm() > margin_m &&
             0.5 * height_m - std::abs(p.z()) > margin_m;
    case Shape::kSphere:
      return radius_m - p.norm() > margin_m;
    case Shape::kMesh: {
      if (!bounds_W.contains(p_W, -margin_m)) return false;
      // Irrational-ish directions so that rays avoid edges and vertices of axis-aligned meshes.
      const Vec3 dirs[3] = {Vec3(0.2718281, 0.3141592, 0.9101).normalized(),
                            Vec3(-0.5772156, 0.8164965, -0.1234567).normalized(),
                            Vec3(0.7071067, -0.6180339, 0.3454915).normalized()};
      int inside_votes = 0;
      for (const Vec3& d : dirs) {
        int crossings = 0;
        for (const Triangle& t : mesh_W.triangles) {
          crossings += ray_crosses(p_W, d, mesh_W.vertices[t[0]], mesh_W.vertices[t[1]],
                                   mesh_W.vertices[t[2]]);
        }
        inside_votes += crossings % 2;
      }
      if (inside_votes < 2) return false;
      if (margin_m <= 0.0) return true;
      for (const Triangle& t : mesh_W.triangles) {
        const Vec3 q = closest_point_on_triangle(p_W, mesh_W.vertices[t[0]], mesh_W.vertices[t[1]],
                                                 mesh_W.vertices[t[2]]);
        if ((q - p_W).norm() <= margin_m) return false;
      }
      return true;
    }
    default:
      return false;
  }
}

std::size_t Scene::add_object(SceneObject object) {
  switch (object.shape) {
    case Shape::kBox:
      object.mesh_O = make_box(object.size_m);
      break;
    case Shape::kCylinder:
      object.mesh_O = make_cylinder(object.radius_m, object.height_m);
      break;
    case Shape::kSphere:
      object.mesh_O = make_sphere(object.radius_m);
      break;
    case Shape::kMesh:
      if (object.scale != 1.0) {
        TriangleMesh scaled;
        scaled.append(object.mesh_O, Isometry3::Identity(), object.scale);
        object.mesh_O = std::move(scaled);
        object.scale = 1.0;
      }
      break;
    default:
      break;  // room parts come with their mesh_O
  }
  object.mesh_W = TriangleMesh();
  object.mesh_W.append(object.mesh_O, object.T_W_O);
  object.bounds_W = object.mesh_W.bounds();
  const auto index = static_cast<std::int32_t>(objects.size());
  world_mesh_.append(object.mesh_W);
  triangle_object_.insert(triangle_object_.end(), object.mesh_W.triangles.size(), index);
  objects.push_back(std::move(object));
  return static_cast<std::size_t>(index);
}

void Scene::add_room(const Vec3& center_m, const Vec3& size_m, const Vec3& wall_color,
                     const Vec3& floor_color, const Vec3& ceiling_color) {
  const TriangleMesh box = make_inward_box(size_m);
  // make_box's triangle order: -x, +x, -y, +y, -z (floor), +z (ceiling); two per face.
  const Shape parts[3] = {Shape::kRoomWalls, Shape::kRoomFloor, Shape::kRoomCeiling};
  const Vec3 colors[3] = {wall_color, floor_color, ceiling_color};
  const char* names[3] = {"room_walls", "room_floor", "room_ceiling"};
  const int first[3] = {0, 8, 10}, count[3] = {8, 2, 2};
  for (int k = 0; k < 3; ++k) {
    SceneObject o;
    o.name = names[k];
    o.shape = parts[k];
    o.size_m = size_m;
    o.color = colors[k];
    o.T_W_O = Isometry3::Identity();
    o.T_W_O.translation() = center_m;
    o.mesh_O.vertices = box.vertices;
    o.mesh_O.triangles.assign(box.triangles.begin() + first[k],
                              box.triangles.begin() + first[k] + count[k]);
    add_object(std::move(o));
  }
}

int Scene::find(const std::string& object_name) const {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == object_name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

constexpr double kBoundsTolerance_m = 1e-6;

Scene load(YamlReader root) {
  Scene scene;
  scene.source_file = root.file();
  root.require("name", scene.name);

  {
    YamlReader b = root.child("bounds_m");
    b.require("min", scene.bounds.min_m);
    b.require("max", scene.bounds.max_m);
    b.finish();
    if (!((scene.bounds.max_m - scene.bounds.min_m).array() > 0.0).all()) {
      root.fail("bounds_m", "max > min in x, y and z");
    }
  }

  std::vector<SceneObject> pending;
  for (YamlReader o : root.sequence("objects")) {
    SceneObject object;
    o.require("name", object.name);
    std::string shape;
    if (!o.has("shape")) o.fail("shape", "a value (this key is required)");
    o.read_choice("shape", shape, {"box", "cylinder", "sphere", "mesh"});
    object.T_W_O = read_pose(o);
    o.read("color", object.color, Range::unit());
    o.read("returns_depth", object.returns_depth);
    o.read("moved", object.moved);
    if (shape == "box") {
      object.shape = Shape::kBox;
      o.require("size_m", object.size_m, Range::positive());
    } else if (shape == "cylinder") {
      object.shape = Shape::kCylinder;
      o.require("radius_m", object.radius_m, Range::positive());
      o.require("height_m", object.height_m, Range::positive());
    } else if (shape == "sphere") {
      object.shape = Shape::kSphere;
      o.require("radius_m", object.radius_m, Range::positive());
    } else {
      object.shape = Shape::kMesh;
      std::string file;
      o.require("file", file);
      o.read("scale", object.scale, Range::positive());
      object.mesh_file = o.resolve_path(file);
      try {
        object.mesh_O = load_mesh_file(object.mesh_file);
      } catch (const MeshError& e) {
        o.fail("file", std::string("a readable OBJ or PLY mesh (") + e.what() + ")");
      }
    }
    o.finish();
    for (const SceneObject& other : pending) {
      if (other.name == object.name) o.fail("name", "a name unique among the objects");
    }
    // Bounds check on the tessellated surface.
    Scene probe;
    probe.add_object(object);
    const Aabb& box = probe.objects.front().bounds_W;
    if (!scene.bounds.contains(box.min_m, kBoundsTolerance_m) ||
        !scene.bounds.contains(box.max_m, kBoundsTolerance_m)) {
      std::ostringstream what;
      what << "an object inside bounds_m (its extent is [" << box.min_m.transpose() << "] .. ["
           << box.max_m.transpose() << "])";
      o.fail("position_m", what.str());
    }
    pending.push_back(std::move(object));
  }
  for (SceneObject& o : pending) scene.add_object(std::move(o));

  if (auto room = root.optional_child("room")) {
    Vec3 center = scene.bounds.center_m(), size = scene.bounds.size_m();
    Vec3 wall(0.85, 0.62, 0.70), floor(0.75, 0.55, 0.62), ceiling(0.95, 0.80, 0.85);
    room->read("center_m", center);
    room->read("size_m", size, Range::positive());
    room->read("wall_color", wall, Range::unit());
    room->read("floor_color", floor, Range::unit());
    room->read("ceiling_color", ceiling, Range::unit());
    room->finish();
    if (!scene.bounds.contains(center - 0.5 * size, kBoundsTolerance_m) ||
        !scene.bounds.contains(center + 0.5 * size, kBoundsTolerance_m)) {
      root.fail("room", "a room inside bounds_m");
    }
    scene.add_room(center, size, wall, floor, ceiling);
  }

  {
    YamlReader s = root.child("start_pose");
    scene.start_pose = read_pose(s);
    s.finish();
    if (!scene.bounds.contains(scene.start_pose.translation())) {
      s.fail("position_m", "a start position inside bounds_m");
    }
  }
  root.finish();
  return scene;
}

}  // namespace

Scene load_scene(const std::filesystem::path& file) {
  return load(YamlReader::from_file(file));
}

Scene load_scene_from_string(const std::string& text, const std::string& name) {
  return load(YamlReader::from_string(text, name));
}

}  // namespace vantage::sim
