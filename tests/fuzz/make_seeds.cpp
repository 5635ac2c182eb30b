// Writes the binary seed inputs of the fuzz targets (the text ones are copies of shipped files):
// DDS payloads filled by the writers vantage_controller and sim_robot use, serialized as Cyclone
// does, and a small map file (as a file, and as the map_file target's fields).
//   fuzz_make_seeds CORPUS_DIR
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "fuzz_dds.hpp"
#include "synthetic_frames.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/mapping/map_file.hpp"
#include "vantage/mapping/tsdf_map.hpp"

namespace {

using namespace vantage;
using namespace vantage::robot_io;
using Bytes = std::vector<std::uint8_t>;

void write_seed(const std::filesystem::path& dir, const std::string& name, const Bytes& bytes) {
  std::filesystem::create_directories(dir);
  write_file_atomically(
      dir / name, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Bytes with_selector(std::uint8_t selector, const Bytes& payload) {
  Bytes out(payload.size() + 1);
  out[0] = selector;
  std::copy(payload.begin(), payload.end(), out.begin() + 1);
  return out;
}

DepthFrame small_frame(bool with_holes) {
  DepthFrame f;
  f.intrinsics = fuzz::fuzz_camera();
  f.stamp_s = 12.5;
  f.depth_m.assign(static_cast<std::size_t>(f.intrinsics.pixel_count()), 1.25f);
  if (with_holes) f.depth_m[3] = f.depth_m[17] = 0.0f;
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_seeds CORPUS_DIR\n";
    return 2;
  }
  const std::filesystem::path corpus = argv[1];

  DepthImageWriter depth_writer;
  for (const bool holes : {false, true}) {
    RosImage image{};
    RosCameraInfo info{};
    depth_writer.fill(small_frame(holes), "camera", image, info);
    write_seed(corpus / "depth_image", holes ? "holes" : "full",
               fuzz::join_parts({serialize(info, sensor_msgs_msg_dds__CameraInfo__desc),
                                 serialize(image, sensor_msgs_msg_dds__Image__desc)}));
  }

  RosClock clock{};
  clock.clock = to_ros_time(42.25);
  write_seed(corpus / "robot_state", "clock",
             with_selector(0, serialize(clock, rosgraph_msgs_msg_dds__Clock__desc)));
  RosPoseStamped pose{};
  pose.header.stamp = to_ros_time(3.5);
  Isometry3 T_W_B = Isometry3::Identity();
  T_W_B.linear() = Eigen::AngleAxisd(0.3, Vec3(0.0, 0.6, 0.8)).toRotationMatrix();
  T_W_B.translation() = Vec3(0.5, -0.25, 1.0);
  pose.pose = to_ros_pose(T_W_B);
  write_seed(corpus / "robot_state", "pose_stamped",
             with_selector(1, serialize(pose, geometry_msgs_msg_dds__PoseStamped__desc)));
  JointStateWriter state_writer;
  RosJointState state{};
  state_writer.fill(3.5, fuzz::kJointNames, {0.1, -0.2, 0.3}, state);
  write_seed(corpus / "robot_state", "joint_state",
             with_selector(2, serialize(state, sensor_msgs_msg_dds__JointState__desc)));

  JointTrajectoryWriter joint_writer;
  RosJointTrajectory joints{};
  joint_writer.fill(4.0, fuzz::kJointNames,
                    {{0.0, {0.1, -0.2, 0.3}}, {0.5, {0.2, -0.1, 0.3}}, {1.0, {0.3, 0.0, 0.2}}},
                    joints);
  write_seed(corpus / "trajectory", "joint_trajectory",
             with_selector(0, serialize(joints, trajectory_msgs_msg_dds__JointTrajectory__desc)));
  MultiDofTrajectoryWriter pose_writer;
  RosMultiDofTrajectory poses{};
  Isometry3 T_W_B2 = T_W_B;
  T_W_B2.translation() += Vec3(0.1, 0.0, 0.0);
  pose_writer.fill(4.0, "world", "camera_body", {{0.0, T_W_B}, {0.75, T_W_B2}}, poses);
  write_seed(
      corpus / "trajectory", "multidof_trajectory",
      with_selector(1, serialize(poses, trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc)));

  // A map of one small room corner, seen once.
  mapping::MapConfig c;
  c.voxel_size_m = 0.1;
  c.bounds_m = {Vec3(-0.4, -0.4, 0.0), Vec3(0.4, 0.4, 0.8)};
  c.threads = 1;
  mapping::TsdfMap map(c);
  DepthFrame f = mapping::testing::render(
      mapping::testing::small_camera(16, 12, 60.0),
      mapping::testing::pose_looking(Vec3(0.0, 0.0, 0.4), Vec3(1.0, 0.2, 0.0)),
      [](const Vec3& o, const Vec3& d) {
        return mapping::testing::hit_box_inside(o, d, Vec3(-0.35, -0.35, 0.05),
                                                Vec3(0.35, 0.35, 0.75));
      });
  f.stamp_s = 0.2;
  if (!map.integrate(f).ok()) {
    std::cerr << "fuzz_make_seeds: the seed map did not integrate\n";
    return 1;
  }
  std::filesystem::create_directories(corpus / "map_file");
  mapping::write_map_file(corpus / "map_file" / "corner.vmap", map.snapshot());
  // The same map as fuzz_map_file's fields (its header after the magic, less the payload size;
  // the uncompressed payload), for the input kind whose checksums the target computes.
  const std::string file = read_file(corpus / "map_file" / "corner.vmap");
  auto field_at = [&]<class T>(std::size_t at, T v = {}) {
    std::memcpy(&v, file.data() + at, sizeof v);
    return v;
  };
  // magic, version, 4 doubles, 2 vec3, flags; the carve counts and shapes; count, stamp, blocks.
  std::size_t at = 8 + 4 + 32 + 48 + 4;
  const auto boxes = field_at(at, std::uint32_t{}), spheres = field_at(at + 4, std::uint32_t{});
  at += 8 + 48 * boxes + 32 * spheres + 8 + 8;
  const auto blocks = field_at(at, std::uint64_t{});
  const auto packed_size = field_at(at + 8, std::uint64_t{});
  const std::size_t header_end = at + 8;  // where the payload size starts
  uLongf raw_size = static_cast<uLongf>(blocks * (12 + 512 * 12));
  Bytes raw(raw_size);
  if (uncompress(raw.data(), &raw_size,
                 reinterpret_cast<const Bytef*>(file.data() + header_end + 8 + 4),
                 static_cast<uLong>(packed_size)) != Z_OK) {
    std::cerr << "fuzz_make_seeds: the seed map does not decompress\n";
    return 1;
  }
  write_seed(corpus / "map_file", "corner_fields",
             fuzz::join_parts({Bytes(file.begin() + 8, file.begin() + header_end), raw}));
  std::cout << "seeds written under " << corpus.string() << "\n";
  return 0;
}
