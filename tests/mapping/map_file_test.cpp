#include "vantage/mapping/map_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include "synthetic_frames.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/mapping/tsdf_map.hpp"

namespace vantage::mapping {
namespace {

MapConfig room_config() {
  MapConfig c;
  c.voxel_size_m = 0.05;
  c.bounds_m = {Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 1.8)};
  c.threads = 2;
  c.unmeasured_surfaces_are_frontier = true;
  return c;
}

// A room seen from its middle, colored, with an initial carve of a box and a sphere.
MapSnapshot mapped_room() {
  TsdfMap map(room_config());
  FreeRegion carve = FreeRegion::cube(Vec3(0.0, 0.0, 0.9), 0.4);
  carve.spheres.push_back({Vec3(0.3, 0.0, 0.9), 0.15});
  map.carve_free(carve);
  const Vec3 lo(-0.95, -0.93, 0.02), hi(0.97, 0.91, 1.75);
  const auto scene = [&](const Vec3& o, const Vec3& d) {
    return testing::hit_box_inside(o, d, lo, hi);
  };
  for (int i = 0; i < 6; ++i) {
    const double a = 1.05 * i;
    DepthFrame f =
        testing::render(testing::small_camera(64, 48, 60.0),
                        testing::pose_looking(Vec3(0.1 * std::cos(a), 0.1 * std::sin(a), 0.9),
                                              Vec3(std::cos(a), std::sin(a), 0.1)),
                        scene);
    f.stamp_s = 0.2 * (i + 1);
    f.color.assign(f.depth_m.size(), Rgb8{static_cast<std::uint8_t>(40 * i), 128, 200});
    EXPECT_TRUE(map.integrate(f).ok());
  }
  return map.snapshot();
}

class MapFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vantage_map_file_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

// Every voxel of a equals the voxel of b at the same index, byte for byte, and the other way.
void expect_bit_identical(const MapSnapshot& a, const MapSnapshot& b) {
  ASSERT_EQ(a.block_count(), b.block_count());
  a.layer().for_each([&](const TsdfLayer::Entry& e) {
    const TsdfBlock* other = b.layer().block(e.index);
    ASSERT_NE(other, nullptr);
    EXPECT_EQ(std::memcmp(e.block->voxels.data(), other->voxels.data(), sizeof(e.block->voxels)),
              0);
  });
}

TEST_F(MapFileTest, RoundTripIsBitIdentical) {
  const MapSnapshot original = mapped_room();
  ASSERT_GT(original.block_count(), 10u);
  const auto path = dir_ / kMapFileName;
  write_map_file(path, original);
  const MapSnapshot loaded = read_map_file(path);
  expect_bit_identical(original, loaded);
  EXPECT_EQ(loaded.integration_count(), original.integration_count());
  EXPECT_EQ(loaded.stamp_s(), original.stamp_s());
  const MapConfig& c = loaded.config();
  EXPECT_EQ(c.voxel_size_m, 0.05);
  EXPECT_EQ(c.truncation_voxels, original.config().truncation_voxels);
  EXPECT_EQ(c.max_weight, original.config().max_weight);
  EXPECT_TRUE(c.unmeasured_surfaces_are_frontier);
  EXPECT_EQ(c.bounds_m.min_m, original.config().bounds_m.min_m);
  EXPECT_EQ(c.bounds_m.max_m, original.config().bounds_m.max_m);
  ASSERT_EQ(loaded.initial_carve().boxes.size(), 1u);
  ASSERT_EQ(loaded.initial_carve().spheres.size(), 1u);
  EXPECT_EQ(loaded.initial_carve().spheres[0].radius_m, 0.15);
  // Queries agree, and writing the loaded map again gives the same bytes.
  EXPECT_EQ(loaded.state_counts(), original.state_counts());
  const auto again = dir_ / "again.vmap";
  write_map_file(again, loaded);
  EXPECT_EQ(read_file(path), read_file(again));
  // Compressed: mostly repeated free voxels.
  EXPECT_LT(std::filesystem::file_size(path), original.block_count() * sizeof(TsdfBlock) / 4);
}

TEST_F(MapFileTest, AnEmptyMapRoundTrips) {
  TsdfMap map(room_config());
  const auto path = dir_ / "empty.vmap";
  write_map_file(path, map.snapshot());
  EXPECT_EQ(read_map_file(path).block_count(), 0u);
}

// The message of the MapFileError that reading `path` throws ("" when it does not throw).
std::string read_error(const std::filesystem::path& path) {
  try {
    read_map_file(path);
  } catch (const MapFileError& e) {
    return e.what();
  }
  return "";
}

TEST_F(MapFileTest, BadFilesAreOneLineErrorsNamingThePath) {
  const auto good = dir_ / "good.vmap";
  write_map_file(good, mapped_room());
  const std::string bytes = read_file(good);
  auto write = [&](const std::string& name, const std::string& content) {
    const auto p = dir_ / name;
    write_file_atomically(p, content);
    return p;
  };
  auto expect_error = [&](const std::filesystem::path& p, const std::string& what) {
    const std::string message = read_error(p);
    EXPECT_NE(message.find(p.string() + ": "), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  };
  expect_error(dir_ / "missing.vmap", "cannot read");
  expect_error(write("ply.vmap", "ply\nformat ascii 1.0\n"), "not a Vantage map file");
  expect_error(write("empty.vmap", ""), "not a Vantage map file");
  // Truncated in the header, in the payload, and only the final checksum missing.
  expect_error(write("short_header.vmap", bytes.substr(0, 40)), "truncated");
  expect_error(write("short_payload.vmap", bytes.substr(0, bytes.size() / 2)), "truncated");
  expect_error(write("no_crc.vmap", bytes.substr(0, bytes.size() - 2)), "truncated");
  expect_error(write("extra.vmap", bytes + "xyz"), "after the end of the map");
  // A flipped bit in the header (the voxel size), in the compressed payload, in the checksum.
  std::string header_bit = bytes;
  header_bit[17] ^= 0x10;
  expect_error(write("header_bit.vmap", header_bit), "header checksum mismatch");
  std::string payload_bit = bytes;
  payload_bit[bytes.size() - 100] ^= 0x01;
  const std::string payload_message = read_error(write("payload_bit.vmap", payload_bit));
  EXPECT_TRUE(payload_message.find("corrupt payload") != std::string::npos ||
              payload_message.find("payload checksum mismatch") != std::string::npos)
      << payload_message;
  std::string crc_bit = bytes;
  crc_bit[bytes.size() - 1] ^= 0x80;
  expect_error(write("crc_bit.vmap", crc_bit), "payload checksum mismatch");
  // Another format version.
  std::string version = bytes;
  version[8] = 7;
  expect_error(write("version.vmap", version), "format version 7, this build reads version 1");
}

TEST_F(MapFileTest, AMapOfAnotherGridIsRejected) {
  const auto path = dir_ / "map.vmap";
  const MapSnapshot loaded = [&] {
    write_map_file(path, mapped_room());
    return read_map_file(path);
  }();
  EXPECT_NO_THROW(check_map_matches(path, loaded, room_config()));
  MapConfig finer = room_config();
  finer.voxel_size_m = 0.02;
  try {
    check_map_matches(path, loaded, finer);
    FAIL() << "a 5 cm map passed for a 2 cm run";
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("voxel size 0.05 m does not match the run's map (0.02 m)"),
              std::string::npos)
        << e.what();
  }
  MapConfig wider = room_config();
  wider.bounds_m.max_m.x() = 2.0;
  try {
    check_map_matches(path, loaded, wider);
    FAIL() << "other bounds passed";
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("bounds"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vantage::mapping
