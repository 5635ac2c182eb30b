#include "vantage/common/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace vantage {
namespace {

// Returns the message of the ConfigError that `f` throws (fails the test if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

TEST(YamlReaderTest, ReadsValuesAndKeepsDefaults) {
  auto r = YamlReader::from_string("a: 1.5\nb: 3\nc: true\nd: hello\ne: [1, 2, 3]\n", "t.yaml");
  double a = 0;
  int b = 0;
  bool c = false;
  std::string d;
  Vec3 e;
  double absent = 7.0;
  EXPECT_TRUE(r.read("a", a));
  EXPECT_TRUE(r.read("b", b));
  EXPECT_TRUE(r.read("c", c));
  EXPECT_TRUE(r.read("d", d));
  EXPECT_TRUE(r.read("e", e));
  EXPECT_FALSE(r.read("missing", absent));
  EXPECT_NO_THROW(r.finish());
  EXPECT_EQ(a, 1.5);
  EXPECT_EQ(b, 3);
  EXPECT_TRUE(c);
  EXPECT_EQ(d, "hello");
  EXPECT_EQ(e, Vec3(1, 2, 3));
  EXPECT_EQ(absent, 7.0);
}

TEST(YamlReaderTest, UnknownKeyNamesFileLineAndKey) {
  auto r = YamlReader::from_string("map:\n  voxel_size_m: 0.02\n  voxle: 3\n", "run.yaml");
  auto map = r.child("map");
  double v = 0;
  map.read("voxel_size_m", v);
  const std::string msg = error_of([&] { map.finish(); });
  EXPECT_NE(msg.find("run.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("map.voxle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
}

TEST(YamlReaderTest, OutOfRangeAndWrongTypeAreErrors) {
  auto r = YamlReader::from_string("x: -1\ny: abc\nz: [1, 2]\nw: .nan\n", "c.yaml");
  double x = 0, y = 0, w = 0;
  Vec3 z;
  EXPECT_NE(error_of([&] { r.read("x", x, Range::positive()); }).find("c.yaml:1: x: expected"),
            std::string::npos);
  EXPECT_NE(error_of([&] { r.read("y", y); }).find("got 'abc'"), std::string::npos);
  EXPECT_NE(error_of([&] { r.read("z", z); }).find("list of 3"), std::string::npos);
  EXPECT_NE(error_of([&] { r.read("w", w); }).find("finite"), std::string::npos);
}

TEST(YamlReaderTest, ChoiceAndRequired) {
  auto r = YamlReader::from_string("mode: fast\n", "c.yaml");
  std::string mode;
  EXPECT_NE(error_of([&] {
              r.read_choice("mode", mode, {"stepped", "threaded"});
            }).find("one of stepped | threaded"),
            std::string::npos);
  std::string scene;
  EXPECT_NE(error_of([&] { r.require("scene", scene); }).find("scene: expected"),
            std::string::npos);
}

TEST(YamlReaderTest, SequenceOfMappingsHasIndexedPaths) {
  auto r = YamlReader::from_string("objects:\n  - {name: a, size: 1}\n  - {name: b, sise: 2}\n",
                                   "s.yaml");
  auto objects = r.sequence("objects");
  ASSERT_EQ(objects.size(), 2u);
  std::string name;
  double size = 0;
  objects[1].read("name", name);
  objects[1].read("size", size);
  const std::string msg = error_of([&] { objects[1].finish(); });
  EXPECT_NE(msg.find("s.yaml:3: objects[1].sise"), std::string::npos) << msg;
}

TEST(YamlReaderTest, ListsOfStringsAndIntegersWithElementLocations) {
  auto r = YamlReader::from_string(
      "names: [a, b]\nseeds:\n  - 1\n  - 7\nbad_names: [a, [b]]\nbad_seeds: [1, -2]\n", "l.yaml");
  std::vector<std::string> names, bad_names;
  std::vector<std::uint64_t> seeds, bad_seeds;
  EXPECT_TRUE(r.read("names", names));
  EXPECT_TRUE(r.read("seeds", seeds));
  EXPECT_EQ(names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(seeds, (std::vector<std::uint64_t>{1, 7}));
  EXPECT_EQ(r.where("seeds", 1), "l.yaml:4: seeds[1]");
  EXPECT_EQ(r.where("names"), "l.yaml:1: names");
  EXPECT_NE(error_of([&] {
              r.read("bad_names", bad_names);
            }).find("l.yaml:5: bad_names: expected a list of non-empty strings"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              r.read("bad_seeds", bad_seeds);
            }).find("l.yaml:6: bad_seeds: expected a list of non-negative integers"),
            std::string::npos);
  EXPECT_TRUE(bad_seeds.empty());
}

TEST(YamlReaderTest, MissingAndCorruptFiles) {
  EXPECT_NE(error_of([] {
              YamlReader::from_file("/nonexistent/x.yaml");
            }).find("/nonexistent/x.yaml: cannot open"),
            std::string::npos);
  EXPECT_NE(error_of([] { YamlReader::from_string("a: [1, 2\n", "bad.yaml"); }).find("bad.yaml:"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              YamlReader::from_string("- 1\n- 2\n", "list.yaml");
            }).find("expected a YAML mapping"),
            std::string::npos);
}

TEST(YamlReaderTest, OverridesReplaceAddAndAreValidatedTheSameWay) {
  auto base = YamlReader::from_string("map:\n  voxel_size_m: 0.02\nseed: 1\n", "run.yaml");
  YAML::Node doc = base.node();
  apply_override(doc, "map.voxel_size_m=0.05");
  apply_override(doc, "seed=7");
  apply_override(doc, "map.typo=1");
  YamlReader r(doc, "run.yaml");
  auto map = r.child("map");
  double v = 0;
  map.read("voxel_size_m", v);
  EXPECT_EQ(v, 0.05);
  const std::string msg = error_of([&] { map.finish(); });
  EXPECT_NE(msg.find("run.yaml:--set: map.typo: unknown key"), std::string::npos) << msg;
  EXPECT_THROW(apply_override(doc, "novalue"), ConfigError);
  EXPECT_THROW(apply_override(doc, "seed.x=1"), ConfigError);
}

TEST(YamlReaderTest, ResolvesPathsRelativeToTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "vantage_yaml_reader_test";
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "c.yaml") << "scene: scenes/a.yaml\n"; }
  auto r = YamlReader::from_file(dir / "c.yaml");
  EXPECT_EQ(r.resolve_path("scenes/a.yaml"), dir / "scenes/a.yaml");
  EXPECT_EQ(r.resolve_path("/abs/b.yaml"), std::filesystem::path("/abs/b.yaml"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vantage
