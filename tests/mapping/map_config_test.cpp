#include "vantage/mapping/map_config.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace vantage::mapping {
namespace {

TEST(MapConfig, DefaultsAreThePapersAndValid) {
  const MapConfig c;
  EXPECT_DOUBLE_EQ(c.voxel_size_m, 0.02);
  EXPECT_DOUBLE_EQ(c.truncation_voxels, 4.0);
  EXPECT_FLOAT_EQ(c.truncation_m(), 0.08f);
  EXPECT_NO_THROW(c.validate());
}

TEST(MapConfig, ReadsYamlAndRejectsUnknownKeysAndBadRanges) {
  YamlReader ok = YamlReader::from_string(
      "voxel_size_m: 0.05\ntruncation_voxels: 3\nmax_weight: 50\n"
      "bounds_min_m: [-1, -1, 0]\nbounds_max_m: [1, 1, 2]\nthreads: 2\n",
      "map.yaml");
  const MapConfig c = read_map_config(ok);
  EXPECT_DOUBLE_EQ(c.voxel_size_m, 0.05);
  EXPECT_DOUBLE_EQ(c.truncation_voxels, 3.0);
  EXPECT_DOUBLE_EQ(c.max_weight, 50.0);
  EXPECT_EQ(c.bounds_m.max_m, Vec3(1, 1, 2));
  EXPECT_EQ(c.threads, 2);

  YamlReader typo = YamlReader::from_string("voxel_size: 0.05\n", "map.yaml");
  EXPECT_THROW(read_map_config(typo), ConfigError);
  YamlReader range = YamlReader::from_string("voxel_size_m: -0.05\n", "map.yaml");
  try {
    read_map_config(range);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("voxel_size_m"), std::string::npos) << e.what();
  }
  YamlReader inverted =
      YamlReader::from_string("bounds_min_m: [0, 0, 0]\nbounds_max_m: [1, -1, 1]\n", "map.yaml");
  EXPECT_THROW(read_map_config(inverted), ConfigError);
}

TEST(MapConfig, ValidateNamesTheField) {
  MapConfig c;
  c.max_weight = 0.5;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_weight"), std::string::npos);
  }
}

}  // namespace
}  // namespace vantage::mapping
