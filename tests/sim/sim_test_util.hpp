// Helpers shared by the sim tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include "test_files.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::sim::testing {

using vantage::testing::scene_path;
using vantage::testing::source_dir;
using vantage::testing::TempDir;

inline SceneObject make_box_object(const std::string& name, const Vec3& size,
                                   const Vec3& position) {
  SceneObject o;
  o.name = name;
  o.shape = Shape::kBox;
  o.size_m = size;
  o.T_W_O.translation() = position;
  return o;
}

inline SceneObject make_sphere_object(const std::string& name, double radius,
                                      const Vec3& position) {
  SceneObject o;
  o.name = name;
  o.shape = Shape::kSphere;
  o.radius_m = radius;
  o.T_W_O.translation() = position;
  return o;
}

}  // namespace vantage::sim::testing
