// The one YAML reader behind every config struct and scene file. It reads a mapping key by key
// into plain structs whose in-class defaults stand when a key is absent, validates ranges, and
// rejects unknown keys (finish()), so a typo never becomes a silent default.
//
// Every error is a ConfigError with one line: "<file>:<line>: <key path>: expected <what>[, got
// <value>]". Thread safety: a reader is used by one thread at a time.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/common/input_error.hpp"

namespace vantage {

class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

// Inclusive numeric range for validated reads.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;  // true: value must be > min
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Range unit() { return {0.0, 1.0, false}; }
};

class YamlReader {
 public:
  // Parses a file. Throws ConfigError when it is missing, unreadable, not YAML or not a mapping.
  static YamlReader from_file(const std::filesystem::path& file);
  // Parses text; `name` stands for the file in messages.
  static YamlReader from_string(const std::string& text, const std::string& name);
  // Wraps a mapping node (e.g. a document after overrides were applied).
  YamlReader(YAML::Node node, std::string file, std::string key_path = "");

  bool has(std::string_view key) const;

  // Reads `key` into `value` when present; leaves `value` (the default) when absent.
  // Returns whether the key was present.
  bool read(std::string_view key, double& value, Range range = {});
  bool read(std::string_view key, int& value, Range range = {});
  bool read(std::string_view key, std::uint64_t& value);
  bool read(std::string_view key, bool& value);
  bool read(std::string_view key, std::string& value);
  bool read(std::string_view key, Vec3& value, Range range = {});
  bool read(std::string_view key, std::vector<double>& value, Range range = {});
  // Lists of non-empty strings and of non-negative integers (names, seeds).
  bool read(std::string_view key, std::vector<std::string>& value);
  bool read(std::string_view key, std::vector<std::uint64_t>& value);
  // A string that must be one of `choices`.
  bool read_choice(std::string_view key, std::string& value,
                   const std::vector<std::string>& choices);

  // Like read(), but the key must be present.
  template <class T, class... Extra>
  void require(std::string_view key, T& value, Extra&&... extra) {
    if (!has(key)) fail(key, "a value (this key is required)");
    read(key, value, std::forward<Extra>(extra)...);
  }

  // A nested mapping. child() requires it; optional_child() returns nullopt when absent.
  YamlReader child(std::string_view key);
  std::optional<YamlReader> optional_child(std::string_view key);
  // A sequence of mappings, e.g. a scene's objects.
  std::vector<YamlReader> sequence(std::string_view key);

  // Throws ConfigError naming the first key of this mapping that no read consumed.
  void finish() const;

  // Throws ConfigError "<file>:<line>: <path.key>: expected <expected>".
  [[noreturn]] void fail(std::string_view key, std::string_view expected) const;
  // Same, for this mapping itself.
  [[noreturn]] void fail_here(std::string_view expected) const;

  // "<file>:<line>: <path.key>" of the value at `key`, or of element `index` of the list there
  // ("...: <path.key>[index]"): for messages about values checked after they were read.
  std::string where(std::string_view key) const;
  std::string where(std::string_view key, std::size_t index) const;

  const std::string& file() const { return file_; }
  const std::string& key_path() const { return path_; }
  // A path relative to the directory of the file this reader came from.
  std::filesystem::path resolve_path(const std::string& relative) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node get(std::string_view key);
  std::string location(const YAML::Node& at) const;
  std::string full_key(std::string_view key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string, std::less<>> consumed_;
};

// Applies "a.b.c=value" to a YAML document: the value is parsed as YAML (so lists like
// [1, 2, 3] work) and replaces or adds the entry. Keys that do not exist are added, so the
// reader's finish() reports an unknown key in the same words as a typo in the file.
// Throws ConfigError for text without '=' or with an empty key.
void apply_override(YAML::Node& root, std::string_view assignment);

// A pose as `{position_m: [x, y, z], rpy_rad: [roll, pitch, yaw]}` (position required, rpy
// optional, 0 by default; make_pose's convention). Reads r's keys; the caller calls finish().
Isometry3 read_pose(YamlReader& r);

}  // namespace vantage
