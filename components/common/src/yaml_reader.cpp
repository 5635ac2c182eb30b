#include "vantage/common/yaml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace vantage {

namespace {

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::string range_text(const Range& r) {
  std::ostringstream os;
  const bool has_min = std::isfinite(r.min);
  const bool has_max = std::isfinite(r.max);
  if (has_min && has_max) {
    os << (r.min_exclusive ? "(" : "[") << r.min << ", " << r.max << "]";
  } else if (has_min) {
    os << (r.min_exclusive ? "> " : ">= ") << r.min;
  } else if (has_max) {
    os << "<= " << r.max;
  }
  return os.str();
}

bool in_range(double v, const Range& r) {
  if (!std::isfinite(v)) return false;
  if (r.min_exclusive ? !(v > r.min) : !(v >= r.min)) return false;
  return v <= r.max;
}

// Rebuilds a node programmatically so it carries no source mark: messages about values that came
// from --set then say "--set" instead of a line of the file.
YAML::Node without_marks(const YAML::Node& n) {
  if (n.IsScalar()) return YAML::Node(n.Scalar());
  if (n.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const YAML::Node& e : n) out.push_back(without_marks(e));
    return out;
  }
  if (n.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& kv : n) out[kv.first.Scalar()] = without_marks(kv.second);
    return out;
  }
  return YAML::Node();
}

bool decode_uint64(const YAML::Node& n, std::uint64_t& value) {
  unsigned long long v = 0;
  if (!n.IsScalar() || n.Scalar().starts_with('-') ||
      !YAML::convert<unsigned long long>::decode(n, v)) {
    return false;
  }
  value = v;
  return true;
}

bool decode_string(const YAML::Node& n, std::string& value) {
  if (!n.IsScalar() || n.Scalar().empty()) return false;
  value = n.Scalar();
  return true;
}

}  // namespace

YamlReader YamlReader::from_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open file (expected a readable YAML file)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return from_string(buffer.str(), file.string());
}

YamlReader YamlReader::from_string(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) {
    throw ConfigError(name + ":1: expected a YAML mapping of keys at the top level");
  }
  return YamlReader(root, name);
}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string key_path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(key_path)) {}

bool YamlReader::has(std::string_view key) const {
  const YAML::Node& n = node_;
  return static_cast<bool>(n[std::string(key)]);
}

YAML::Node YamlReader::get(std::string_view key) {
  consumed_.emplace(key);
  const YAML::Node& n = node_;
  return n[std::string(key)];
}

std::string YamlReader::location(const YAML::Node& at) const {
  const YAML::Mark m = at.Mark();
  if (m.line < 0) return file_ + ":--set";  // a node added by apply_override()
  return file_ + ":" + std::to_string(m.line + 1);
}

std::string YamlReader::full_key(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void YamlReader::fail(std::string_view key, std::string_view expected) const {
  const YAML::Node& n = node_;
  const YAML::Node value = n[std::string(key)];
  std::string msg = where(key) + ": expected " + std::string(expected);
  if (value) msg += ", got " + scalar_text(value);
  throw ConfigError(msg);
}

std::string YamlReader::where(std::string_view key) const {
  const YAML::Node& n = node_;
  const YAML::Node value = n[std::string(key)];
  return (value ? location(value) : location(node_)) + ": " + full_key(key);
}

std::string YamlReader::where(std::string_view key, std::size_t index) const {
  const YAML::Node& n = node_;
  const YAML::Node list = n[std::string(key)];
  const YAML::Node element = list && list.IsSequence() && index < list.size() ? list[index] : list;
  return (element ? location(element) : location(node_)) + ": " + full_key(key) + "[" +
         std::to_string(index) + "]";
}

void YamlReader::fail_here(std::string_view expected) const {
  throw ConfigError(location(node_) + ": " + (path_.empty() ? "(top level)" : path_) +
                    ": expected " + std::string(expected));
}

bool YamlReader::read(std::string_view key, double& value, Range range) {
  const YAML::Node n = get(key);
  if (!n) return false;
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !in_range(v, range)) {
    fail(key, "a finite number" + (range_text(range).empty() ? "" : " in " + range_text(range)));
  }
  value = v;
  return true;
}

bool YamlReader::read(std::string_view key, int& value, Range range) {
  const YAML::Node n = get(key);
  if (!n) return false;
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v) ||
      !in_range(static_cast<double>(v), range) || v > std::numeric_limits<int>::max() ||
      v < std::numeric_limits<int>::min()) {
    fail(key, "an integer" + (range_text(range).empty() ? "" : " in " + range_text(range)));
  }
  value = static_cast<int>(v);
  return true;
}

bool YamlReader::read(std::string_view key, std::uint64_t& value) {
  const YAML::Node n = get(key);
  if (!n) return false;
  if (!decode_uint64(n, value)) fail(key, "a non-negative integer");
  return true;
}

bool YamlReader::read(std::string_view key, bool& value) {
  const YAML::Node n = get(key);
  if (!n) return false;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(key, "true or false");
  value = v;
  return true;
}

bool YamlReader::read(std::string_view key, std::string& value) {
  const YAML::Node n = get(key);
  if (!n) return false;
  if (!decode_string(n, value)) fail(key, "a non-empty string");
  return true;
}

bool YamlReader::read(std::string_view key, Vec3& value, Range range) {
  std::vector<double> v;
  const YAML::Node n = get(key);
  if (!n) return false;
  if (!n.IsSequence() || n.size() != 3) fail(key, "a list of 3 numbers [x, y, z]");
  read(key, v, range);
  value = Vec3(v[0], v[1], v[2]);
  return true;
}

bool YamlReader::read(std::string_view key, std::vector<double>& value, Range range) {
  const YAML::Node n = get(key);
  if (!n) return false;
  const std::string what =
      "a list of finite numbers" + (range_text(range).empty() ? "" : " in " + range_text(range));
  if (!n.IsSequence()) fail(key, what);
  std::vector<double> out;
  out.reserve(n.size());
  for (const YAML::Node& e : n) {
    double v = 0.0;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, v) || !in_range(v, range)) {
      fail(key, what);
    }
    out.push_back(v);
  }
  value = std::move(out);
  return true;
}

namespace {

// A list whose every element `decode` accepts; false (value untouched) when it is not one.
template <class T, class Decode>
bool decode_list(const YAML::Node& n, std::vector<T>& value, Decode decode) {
  if (!n.IsSequence()) return false;
  std::vector<T> out(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!decode(n[i], out[i])) return false;
  }
  value = std::move(out);
  return true;
}

}  // namespace

bool YamlReader::read(std::string_view key, std::vector<std::string>& value) {
  const YAML::Node n = get(key);
  if (!n) return false;
  if (!decode_list(n, value, decode_string)) fail(key, "a list of non-empty strings");
  return true;
}

bool YamlReader::read(std::string_view key, std::vector<std::uint64_t>& value) {
  const YAML::Node n = get(key);
  if (!n) return false;
  if (!decode_list(n, value, decode_uint64)) fail(key, "a list of non-negative integers");
  return true;
}

bool YamlReader::read_choice(std::string_view key, std::string& value,
                             const std::vector<std::string>& choices) {
  std::string v;
  if (!has(key)) {
    consumed_.emplace(key);
    return false;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
  const YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, "one of " + list);
  v = n.Scalar();
  bool ok = false;
  for (const auto& c : choices) ok = ok || c == v;
  if (!ok) fail(key, "one of " + list);
  value = v;
  return true;
}

YamlReader YamlReader::child(std::string_view key) {
  auto c = optional_child(key);
  if (!c) fail(key, "a mapping (this key is required)");
  return std::move(*c);
}

std::optional<YamlReader> YamlReader::optional_child(std::string_view key) {
  const YAML::Node n = get(key);
  if (!n) return std::nullopt;
  if (!n.IsMap()) fail(key, "a mapping of keys");
  return YamlReader(n, file_, full_key(key));
}

std::vector<YamlReader> YamlReader::sequence(std::string_view key) {
  const YAML::Node n = get(key);
  std::vector<YamlReader> out;
  if (!n) return out;
  if (!n.IsSequence()) fail(key, "a list of mappings");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string path = full_key(key) + "[" + std::to_string(i) + "]";
    if (!e.IsMap()) {
      throw ConfigError(location(e) + ": " + path + ": expected a mapping of keys");
    }
    out.emplace_back(e, file_, path);
  }
  return out;
}

void YamlReader::finish() const {
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {  // `[a, b]: x` or `? {a: 1}`: YAML allows it, a config not
      throw ConfigError(location(kv.first) + ": " + (path_.empty() ? "the file" : path_) +
                        ": a key that is a list or a mapping (expected names as keys)");
    }
    const std::string key = kv.first.Scalar();
    if (!consumed_.contains(key)) {
      throw ConfigError(location(kv.first) + ": " + full_key(key) +
                        ": unknown key (expected one of the documented keys; see "
                        "docs/config.md)");
    }
  }
}

std::filesystem::path YamlReader::resolve_path(const std::string& relative) const {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return p;
  return std::filesystem::path(file_).parent_path() / p;
}

void apply_override(YAML::Node& root, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw ConfigError("--set " + std::string(assignment) + ": expected key=value");
  }
  const std::string key(assignment.substr(0, eq));
  const std::string text(assignment.substr(eq + 1));
  YAML::Node value;
  try {
    value = without_marks(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key + ": invalid YAML value '" + text + "': " + e.msg);
  }
  // Walk the dotted path, creating mappings as needed. yaml-cpp nodes are handles: assigning
  // through a copy writes into the document.
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& p : parts) {
    if (p.empty())
      throw ConfigError("--set " + key + ": expected a dotted key like map.voxel_size_m");
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next && !next.IsMap()) {
      throw ConfigError("--set " + key + ": " + parts[i] + " is not a mapping");
    }
    if (!next) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

Isometry3 read_pose(YamlReader& r) {
  Vec3 position = Vec3::Zero(), rpy = Vec3::Zero();
  r.require("position_m", position);
  r.read("rpy_rad", rpy);
  return make_pose(position, rpy);
}

}  // namespace vantage
