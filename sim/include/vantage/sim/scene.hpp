// Scenes: the world the simulated camera sees, loaded from the YAML scene files of
// config/scenes/ (SIMENV0/1/2 and users' scenes). World frame W: z up, metres.
//
// Scene file keys (anything else is an error):
//   name: <string>
//   bounds_m: {min: [x, y, z], max: [x, y, z]}        mapped volume, world frame
//   room: {center_m: [3], size_m: [3], wall_color: [3], floor_color: [3], ceiling_color: [3]}
//        optional, a closed box seen from inside; it must lie inside bounds_m (walls may lie
//        exactly on the bounds)
//   objects: list of {name, shape: box|cylinder|sphere|mesh, position_m: [3], rpy_rad: [3],
//        color: [3], returns_depth: bool, moved: bool} plus, per shape,
//        box: size_m: [3] (full extents); cylinder: radius_m, height_m (axis z, centred);
//        sphere: radius_m; mesh: file (relative to the scene file, .obj or .ply), scale
//   start_pose: {position_m: [3], rpy_rad: [3]}        body frame (x forward, y left, z up)
// R = Rz(yaw) * Ry(pitch) * Rx(roll). Errors are vantage::ConfigError with one line
// "<file>:<line>: <key>: expected ..." (unknown key, wrong arity, non-positive size, missing or
// malformed mesh file, object or start pose outside the bounds).
//
// Thread safety: a Scene is a plain value; const access from many threads is safe.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/common/mesh.hpp"

namespace vantage::sim {

enum class Shape { kBox, kCylinder, kSphere, kMesh, kRoomWalls, kRoomFloor, kRoomCeiling };
const char* shape_name(Shape shape);

struct SceneObject {
  std::string name;
  Shape shape = Shape::kBox;
  // Shape parameters, object frame O, metres. box/room: size_m = full extents; cylinder:
  // radius_m, height_m; sphere: radius_m; mesh: mesh_file (resolved path) and scale.
  Vec3 size_m = Vec3::Zero();
  double radius_m = 0.0;
  double height_m = 0.0;
  std::filesystem::path mesh_file;
  double scale = 1.0;
  Isometry3 T_W_O = Isometry3::Identity();  // object frame -> world
  Vec3 color = Vec3(0.7, 0.7, 0.7);         // linear RGB in [0, 1]
  bool returns_depth = true;                // false: the depth sensor gets no reading from it
  bool moved = false;                       // differs from the background scene
  bool is_room() const {
    return shape == Shape::kRoomWalls || shape == Shape::kRoomFloor || shape == Shape::kRoomCeiling;
  }

  TriangleMesh mesh_O;  // surface in the object frame (mesh files: scaled)
  TriangleMesh mesh_W;  // the same surface in the world frame
  Aabb bounds_W;        // bounds of mesh_W

  // True when p_W lies inside the solid deeper than margin_m (analytic for primitives; for mesh
  // objects by ray parity, majority of three directions, plus a distance check — meshes are
  // expected to be closed). Room parts are hollow: always false.
  bool contains(const Vec3& p_W, double margin_m = 0.0) const;
};

class Scene {
 public:
  std::string name;
  std::filesystem::path source_file;             // empty for scenes built in code
  Aabb bounds;                                   // mapped volume, world frame
  Isometry3 start_pose = Isometry3::Identity();  // robot body pose T_W_B at start
  // The file's objects in file order (index i = object id i), followed by the room's walls,
  // floor and ceiling (shape kRoom*) when the file has a room.
  std::vector<SceneObject> objects;

  // Appends an object and fills its mesh_O / mesh_W / bounds_W from its shape parameters
  // (mesh objects: from mesh_O as given, scaled). Returns its index.
  std::size_t add_object(SceneObject object);
  // Adds the room's three parts as an inward box centred at center_m with full extents size_m.
  void add_room(const Vec3& center_m, const Vec3& size_m, const Vec3& wall_color,
                const Vec3& floor_color, const Vec3& ceiling_color);

  // Every object's world triangles in one soup, object by object in index order (rebuilt by
  // add_object); triangle_object()[t] is the object index of triangle t.
  const TriangleMesh& triangles() const { return world_mesh_; }
  const std::vector<std::int32_t>& triangle_object() const { return triangle_object_; }
  // Index of the object called `name`, or -1.
  int find(const std::string& name) const;

 private:
  TriangleMesh world_mesh_;
  std::vector<std::int32_t> triangle_object_;
};

// Loads and validates a scene file (see the key list above). Throws vantage::ConfigError.
Scene load_scene(const std::filesystem::path& file);
// The same from text; `name` stands for the file in messages and mesh paths resolve against
// its directory.
Scene load_scene_from_string(const std::string& text, const std::string& name);

}  // namespace vantage::sim
