#include "vantage/sim/scene.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "sim_test_util.hpp"
#include "vantage/common/yaml_reader.hpp"

namespace vantage::sim {
namespace {

using testing::scene_path;
using testing::TempDir;

const char* kValid =
    "name: t\n"                                                                 // 1
    "bounds_m: {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 2.0]}\n"                // 2
    "objects:\n"                                                                // 3
    "  - name: a\n"                                                             // 4
    "    shape: box\n"                                                          // 5
    "    size_m: [0.2, 0.2, 0.2]\n"                                             // 6
    "    position_m: [0.0, 0.0, 0.1]\n"                                         // 7
    "start_pose: {position_m: [0.0, -0.6, 1.2], rpy_rad: [0, 0.3, 1.5708]}\n";  // 8

// Loads `text` as <dir>/scene.yaml and returns the ConfigError message ("" when it loads).
std::string load_error(const std::string& text, const std::filesystem::path& dir) {
  const auto file = dir / "scene.yaml";
  std::ofstream(file) << text;
  try {
    load_scene(file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

void expect_names(const std::string& msg, const std::string& file_line, const std::string& key) {
  EXPECT_NE(msg.find(file_line), std::string::npos) << msg;
  EXPECT_NE(msg.find(key), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}

TEST(SceneLoader, ValidTextLoads) {
  TempDir dir("scene-ok");
  EXPECT_EQ(load_error(kValid, dir.path()), "");
  const Scene s = load_scene(dir.path() / "scene.yaml");
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].mesh_W.triangles.size(), 12u);
  EXPECT_NEAR(s.objects[0].bounds_W.min_m.z(), 0.0, 1e-12);
  // rpy [0, 0.3, 1.5708]: body x (forward) points along +y, tilted down.
  const Vec3 forward = s.start_pose.linear().col(0);
  EXPECT_NEAR(forward.y(), std::cos(0.3), 1e-4);
  EXPECT_NEAR(forward.z(), -std::sin(0.3), 1e-4);
}

TEST(SceneLoader, UnknownKeyNamesFileLineAndKey) {
  TempDir dir("scene-unknown");
  const std::string msg = load_error(
      replace(kValid, "    shape: box\n", "    shape: box\n    colour: [1, 0, 0]\n"), dir.path());
  expect_names(msg, "scene.yaml:6", "objects[0].colour");
}

TEST(SceneLoader, WrongArityNamesFileLineAndKey) {
  TempDir dir("scene-arity");
  const std::string msg = load_error(replace(kValid, "[0.0, 0.0, 0.1]", "[0.0, 0.1]"), dir.path());
  expect_names(msg, "scene.yaml:7", "objects[0].position_m");
}

TEST(SceneLoader, NonPositiveSizeNamesFileLineAndKey) {
  TempDir dir("scene-size");
  const std::string msg =
      load_error(replace(kValid, "[0.2, 0.2, 0.2]", "[0.2, 0.0, 0.2]"), dir.path());
  expect_names(msg, "scene.yaml:6", "objects[0].size_m");
  const std::string radius = load_error(replace(replace(kValid, "shape: box", "shape: sphere"),
                                                "size_m: [0.2, 0.2, 0.2]", "radius_m: -0.1"),
                                        dir.path());
  expect_names(radius, "scene.yaml:6", "objects[0].radius_m");
}

TEST(SceneLoader, MissingMeshFileNamesFileLineAndKey) {
  TempDir dir("scene-mesh");
  const std::string msg =
      load_error(replace(kValid, "    shape: box\n    size_m: [0.2, 0.2, 0.2]\n",
                         "    shape: mesh\n    file: meshes/nothing.obj\n"),
                 dir.path());
  expect_names(msg, "scene.yaml:6", "objects[0].file");
  EXPECT_NE(msg.find("nothing.obj"), std::string::npos) << msg;
}

TEST(SceneLoader, CorruptMeshFileNamesFileLineAndKey) {
  TempDir dir("scene-corrupt");
  std::ofstream(dir.path() / "bad.ply") << "ply\nformat ascii 1.0\nend_header\n";
  const std::string msg =
      load_error(replace(kValid, "    shape: box\n    size_m: [0.2, 0.2, 0.2]\n",
                         "    shape: mesh\n    file: bad.ply\n"),
                 dir.path());
  expect_names(msg, "scene.yaml:6", "objects[0].file");
}

TEST(SceneLoader, ObjectOutsideBoundsNamesFileLineAndKey) {
  TempDir dir("scene-outside");
  const std::string msg =
      load_error(replace(kValid, "[0.0, 0.0, 0.1]", "[0.95, 0.0, 0.1]"), dir.path());
  expect_names(msg, "scene.yaml:7", "objects[0].position_m");
  EXPECT_NE(msg.find("inside bounds_m"), std::string::npos) << msg;
  // Rotated objects are checked on their rotated extent.
  const std::string rotated =
      load_error(replace(kValid, "    position_m: [0.0, 0.0, 0.1]\n",
                         "    position_m: [0.0, 0.0, 0.1]\n    rpy_rad: [0.0, 0.7, 0.0]\n"),
                 dir.path());
  expect_names(rotated, "scene.yaml:7", "objects[0].position_m");
}

TEST(SceneLoader, MissingRequiredKeyAndBadShape) {
  TempDir dir("scene-required");
  expect_names(load_error(replace(kValid, "    size_m: [0.2, 0.2, 0.2]\n", ""), dir.path()),
               "scene.yaml:4", "objects[0].size_m");
  expect_names(load_error(replace(kValid, "shape: box", "shape: cone"), dir.path()), "scene.yaml:5",
               "objects[0].shape");
  expect_names(load_error(replace(kValid, "name: t\n", ""), dir.path()), "scene.yaml:1", "name");
}

// The support below each object: the floor, or another object's top within 1 mm and
// overlapping in x-y.
bool rests_on_support(const Scene& scene, std::size_t i, double floor_z) {
  const Aabb& b = scene.objects[i].bounds_W;
  if (std::abs(b.min_m.z() - floor_z) < 1e-3) return true;
  for (std::size_t j = 0; j < scene.objects.size(); ++j) {
    const SceneObject& o = scene.objects[j];
    if (j == i || o.is_room()) continue;
    const bool touches = std::abs(o.bounds_W.max_m.z() - b.min_m.z()) < 1e-3;
    const bool overlaps = o.bounds_W.min_m.x() < b.max_m.x() &&
                          b.min_m.x() < o.bounds_W.max_m.x() &&
                          o.bounds_W.min_m.y() < b.max_m.y() && b.min_m.y() < o.bounds_W.max_m.y();
    if (touches && overlaps) return true;
  }
  return false;
}

// Points on every triangle of `m` (vertices and a barycentric grid).
std::vector<Vec3> surface_points(const TriangleMesh& m) {
  std::vector<Vec3> out;
  for (const Triangle& t : m.triangles) {
    for (int a = 0; a <= 6; ++a) {
      for (int b = 0; a + b <= 6; ++b) {
        const double u = a / 6.0, v = b / 6.0;
        out.push_back(m.vertices[t[0]] + u * (m.vertices[t[1]] - m.vertices[t[0]]) +
                      v * (m.vertices[t[2]] - m.vertices[t[0]]));
      }
    }
  }
  return out;
}

void check_physical(const Scene& scene) {
  SCOPED_TRACE(scene.name);
  const Aabb& bounds = scene.bounds;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    EXPECT_TRUE(bounds.contains(o.bounds_W.min_m, 1e-9) && bounds.contains(o.bounds_W.max_m, 1e-9))
        << o.name;
    if (o.is_room()) continue;
    EXPECT_TRUE(rests_on_support(scene, i, bounds.min_m.z())) << o.name << " floats";
    const auto points = surface_points(o.mesh_W);
    for (std::size_t j = 0; j < scene.objects.size(); ++j) {
      if (j == i || scene.objects[j].is_room()) continue;
      std::size_t inside = 0;
      for (const Vec3& p : points) inside += scene.objects[j].contains(p, 1e-3);
      EXPECT_EQ(inside, 0u) << o.name << " penetrates " << scene.objects[j].name;
    }
  }
}

TEST(Scenes, SimenvFilesLoadInsideBoundsAndRestOnSupports) {
  const Scene s0 = load_scene(scene_path("simenv0.yaml"));
  const Scene s1 = load_scene(scene_path("simenv1.yaml"));
  const Scene s2 = load_scene(scene_path("simenv2.yaml"));
  for (const Scene* s : {&s0, &s1, &s2}) {
    check_physical(*s);
    EXPECT_NEAR(s->bounds.size_m().x(), 2.0, 1e-12);
    EXPECT_NEAR(s->bounds.size_m().z(), 2.0, 1e-12);
    ASSERT_GE(s->find("room_walls"), 0);
    ASSERT_GE(s->find("table_yellow_top"), 0);
    ASSERT_GE(s->find("table_orange_top"), 0);
    EXPECT_TRUE(s->bounds.contains(s->start_pose.translation(), -0.1));
  }
  auto movable = [](const Scene& s) {
    int n = 0;
    for (const auto& o : s.objects) n += o.moved;
    return n;
  };
  EXPECT_EQ(movable(s0), 0);
  EXPECT_EQ(movable(s1), 1);
  EXPECT_EQ(movable(s2), 4);
  // The tables stand in the same places in all three scenes.
  for (const Scene* s : {&s1, &s2}) {
    for (const SceneObject& o : s0.objects) {
      const int j = s->find(o.name);
      ASSERT_GE(j, 0) << o.name;
      EXPECT_TRUE(o.T_W_O.isApprox(s->objects[j].T_W_O)) << o.name;
      EXPECT_EQ(o.size_m, s->objects[j].size_m) << o.name;
    }
  }
  // SIMENV2's beam rests on both pillars, leaving a hole under it.
  const auto& beam = s2.objects[s2.find("beam")].bounds_W;
  const auto& left = s2.objects[s2.find("pillar_left")].bounds_W;
  const auto& right = s2.objects[s2.find("pillar_right")].bounds_W;
  EXPECT_NEAR(beam.min_m.z(), left.max_m.z(), 1e-9);
  EXPECT_NEAR(beam.min_m.z(), right.max_m.z(), 1e-9);
  EXPECT_GT(right.min_m.x() - left.max_m.x(), 0.1);
}

TEST(Scenes, MeshDemoLoadsObjAndPlyObjects) {
  const Scene s = load_scene(scene_path("mesh_demo.yaml"));
  check_physical(s);
  const SceneObject& pyramid = s.objects[s.find("pyramid")];
  const SceneObject& prism = s.objects[s.find("prism")];
  EXPECT_EQ(pyramid.shape, Shape::kMesh);
  EXPECT_EQ(pyramid.mesh_W.triangles.size(), 6u);
  EXPECT_NEAR(pyramid.bounds_W.max_m.z(), 0.74 + 0.18, 1e-6);
  EXPECT_NEAR(prism.bounds_W.max_m.z(), 0.74 + 1.2 * 0.1, 1e-6);  // scale 1.2
  EXPECT_TRUE(pyramid.contains(Vec3(0.20, 0.30, 0.78)));
  EXPECT_FALSE(pyramid.contains(Vec3(0.20, 0.30, 0.95)));
  EXPECT_EQ(s.triangle_object().size(), s.triangles().triangles.size());
}

TEST(Scenes, ContainsIsAnalyticForPrimitives) {
  Scene s;
  SceneObject cyl;
  cyl.name = "c";
  cyl.shape = Shape::kCylinder;
  cyl.radius_m = 0.1;
  cyl.height_m = 0.4;
  cyl.T_W_O = make_pose(Vec3(1, 0, 0), Vec3(M_PI / 2, 0, 0));  // axis along -y
  s.add_object(cyl);
  const SceneObject& c = s.objects[0];
  EXPECT_TRUE(c.contains(Vec3(1, 0.19, 0)));
  EXPECT_FALSE(c.contains(Vec3(1, 0.21, 0)));
  EXPECT_FALSE(c.contains(Vec3(1, 0, 0.11)));
  EXPECT_FALSE(c.contains(Vec3(1, 0, 0.095), 0.01));
}

}  // namespace
}  // namespace vantage::sim
