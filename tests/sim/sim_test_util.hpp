// Helpers shared by the sim tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include "vantage/sim/scene.hpp"

namespace vantage::sim::testing {

inline std::filesystem::path source_dir() {
  return VANTAGE_SOURCE_DIR;
}
inline std::filesystem::path scene_path(const std::string& file) {
  return source_dir() / "config" / "scenes" / file;
}

// A fresh directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("vantage-sim-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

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
