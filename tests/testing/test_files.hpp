// Files for tests, shared by every test folder: the source tree's paths (VANTAGE_SOURCE_DIR, set
// by each test target) and scratch directories.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace vantage::testing {

#ifdef VANTAGE_SOURCE_DIR
inline std::filesystem::path source_dir() {
  return VANTAGE_SOURCE_DIR;
}
inline std::filesystem::path scene_path(const std::string& file) {
  return source_dir() / "config" / "scenes" / file;
}
#endif

// A fresh directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("vantage-" + tag + "-" + std::to_string(::getpid()));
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

}  // namespace vantage::testing
