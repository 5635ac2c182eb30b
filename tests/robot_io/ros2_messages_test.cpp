// The ROS 2 wire types and their conversions: golden CDR bytes built by hand from ROS 2's
// published definitions (plain CDR, little-endian, XCDR1 alignment: a double at a multiple of 8
// from the start of the payload) decode to the expected fields and are what Cyclone writes;
// every conversion round-trips through Cyclone's serializer; bad messages are one-line errors.
#include "vantage/robot_io/ros2_messages.hpp"

#include <dds/dds.h>
#include <gtest/gtest.h>

#include "cdr.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace vantage::robot_io {
namespace {

// A golden sample's bytes without its encapsulation header ("00 01 00 00": CDR, little-endian).
Bytes payload_of(std::initializer_list<std::uint8_t> golden) {
  Bytes b(golden);
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 0x01);
  return Bytes(b.begin() + 4, b.end());
}

TEST(Ros2Wire, TypeNamesAreRos2s) {
  EXPECT_STREQ(sensor_msgs_msg_dds__Image__desc.m_typename, "sensor_msgs::msg::dds_::Image_");
  EXPECT_STREQ(sensor_msgs_msg_dds__CameraInfo__desc.m_typename,
               "sensor_msgs::msg::dds_::CameraInfo_");
  EXPECT_STREQ(sensor_msgs_msg_dds__JointState__desc.m_typename,
               "sensor_msgs::msg::dds_::JointState_");
  EXPECT_STREQ(trajectory_msgs_msg_dds__JointTrajectory__desc.m_typename,
               "trajectory_msgs::msg::dds_::JointTrajectory_");
  EXPECT_STREQ(trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc.m_typename,
               "trajectory_msgs::msg::dds_::MultiDOFJointTrajectory_");
  EXPECT_STREQ(rosgraph_msgs_msg_dds__Clock__desc.m_typename, "rosgraph_msgs::msg::dds_::Clock_");
  EXPECT_STREQ(geometry_msgs_msg_dds__PoseStamped__desc.m_typename,
               "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_STREQ(visualization_msgs_msg_dds__Marker__desc.m_typename,
               "visualization_msgs::msg::dds_::Marker_");
  EXPECT_STREQ(nav_msgs_msg_dds__Path__desc.m_typename, "nav_msgs::msg::dds_::Path_");
}

TEST(Ros2Wire, GoldenClock) {
  // rosgraph_msgs/Clock {clock: {sec: 1700000000, nanosec: 500000000}}.
  const Bytes payload =
      payload_of({0x00, 0x01, 0x00, 0x00, 0x00, 0xf1, 0x53, 0x65, 0x00, 0x65, 0xcd, 0x1d});
  const Received<RosClock> clock(payload, rosgraph_msgs_msg_dds__Clock__desc);
  ASSERT_TRUE(clock.valid());
  double t = 0.0;
  EXPECT_EQ(decode_time(clock->clock, t), "");
  EXPECT_EQ(t, 1700000000.5);
  const RosClock mine{to_ros_time(1700000000.5)};
  EXPECT_EQ(serialize(mine, rosgraph_msgs_msg_dds__Clock__desc), payload);
}

TEST(Ros2Wire, GoldenImage) {
  // sensor_msgs/Image: stamp {1, 2}, frame_id "cam", 2 x 1, "32FC1", little-endian, step 4,
  // depths 1 m and 2 m. One pad byte after is_bigendian aligns step to 4.
  const Bytes payload = payload_of(
      {0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x04, 0x00,
       0x00, 0x00, 0x63, 0x61, 0x6d, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
       0x06, 0x00, 0x00, 0x00, 0x33, 0x32, 0x46, 0x43, 0x31, 0x00, 0x00, 0x00, 0x04, 0x00,
       0x00, 0x00, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x40});
  const Received<RosImage> image(payload, sensor_msgs_msg_dds__Image__desc);
  ASSERT_TRUE(image.valid());
  EXPECT_EQ(image->header.stamp.sec, 1);
  EXPECT_EQ(image->header.stamp.nanosec, 2u);
  EXPECT_STREQ(image->header.frame_id, "cam");
  EXPECT_EQ(image->height, 2u);
  EXPECT_EQ(image->width, 1u);
  EXPECT_STREQ(image->encoding, "32FC1");
  EXPECT_EQ(image->is_bigendian, 0);
  EXPECT_EQ(image->step, 4u);
  ASSERT_EQ(image->data._length, 8u);
  float z[2];
  std::memcpy(z, image->data._buffer, 8);
  EXPECT_EQ(z[0], 1.0f);
  EXPECT_EQ(z[1], 2.0f);
  EXPECT_EQ(serialize(*image, sensor_msgs_msg_dds__Image__desc), payload);
}

TEST(Ros2Wire, GoldenJointStateAlignsDoublesToEight) {
  // sensor_msgs/JointState: stamp {1, 2}, frame_id "", name ["joint1"], position [1.5], no
  // velocity or effort. XCDR1 puts the double at offset 40, after 4 bytes of padding.
  const Bytes payload = payload_of(
      {0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00,
       0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x07, 0x00, 0x00, 0x00, 0x6a, 0x6f,
       0x69, 0x6e, 0x74, 0x31, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
       0x00, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x3f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});
  const Received<RosJointState> state(payload, sensor_msgs_msg_dds__JointState__desc);
  ASSERT_TRUE(state.valid());
  double t = 0.0;
  std::vector<double> q;
  EXPECT_EQ(decode_joint_state(*state, {"joint1"}, t, q), "");
  EXPECT_EQ(t, 1.000000002);
  EXPECT_EQ(q, std::vector<double>{1.5});
  EXPECT_EQ(serialize(*state, sensor_msgs_msg_dds__JointState__desc), payload);
}

TEST(Ros2Wire, TruncatedPayloadIsRejectedByTheReader) {
  const Bytes payload = payload_of({0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x02, 0x00,
                                    0x00, 0x00, 0x04, 0x00, 0x00, 0x00, 0x63, 0x61});
  const Received<RosImage> image(payload, sensor_msgs_msg_dds__Image__desc);
  EXPECT_FALSE(image.valid());
}

TEST(RosTime, SecondsAndBack) {
  const RosTime t = to_ros_time(12.25);
  EXPECT_EQ(t.sec, 12);
  EXPECT_EQ(t.nanosec, 250000000u);
  EXPECT_EQ(to_ros_time(0.9999999999).sec, 1);  // rounds up into the next second
  EXPECT_EQ(to_ros_time(0.9999999999).nanosec, 0u);
  EXPECT_THROW(to_ros_time(-1.0), std::invalid_argument);
  EXPECT_THROW(to_ros_time(std::nan("")), std::invalid_argument);
  double s = 0.0;
  EXPECT_NE(decode_time({1, 1000000000u}, s).find("nanosec"), std::string::npos);
  EXPECT_NE(decode_time({-1, 0}, s).find("sec -1"), std::string::npos);
}

CameraIntrinsics small_camera() {
  CameraIntrinsics K;
  K.width_px = 4;
  K.height_px = 3;
  K.fx_px = K.fy_px = 3.3;
  K.cx_px = 1.5;
  K.cy_px = 1.0;
  return K;
}

DepthFrame small_frame() {
  DepthFrame f;
  f.intrinsics = small_camera();
  f.stamp_s = 7.5;
  f.depth_m = {0.5f, 1.0f, 0.0f, 1.25f, 2.0f, 3.5f, 0.0f, 0.75f, 1.5f, 1.5f, 1.5f, 4.0f};
  return f;
}

TEST(DepthImage, RoundTripsThroughCdrWithNoReadingAsNan) {
  const DepthFrame frame = small_frame();
  DepthImageWriter writer;
  RosImage image;
  RosCameraInfo info;
  writer.fill(frame, "camera_optical", image, info);
  EXPECT_STREQ(image.encoding, "32FC1");
  EXPECT_TRUE(std::isnan(reinterpret_cast<const float*>(image.data._buffer)[2]));  // REP 118
  EXPECT_EQ(info.k[0], 3.3);
  EXPECT_EQ(info.k[2], 1.5);
  EXPECT_EQ(info.p[10], 1.0);
  const Received<RosImage> got_image(serialize(image, sensor_msgs_msg_dds__Image__desc),
                                     sensor_msgs_msg_dds__Image__desc);
  const Received<RosCameraInfo> got_info(serialize(info, sensor_msgs_msg_dds__CameraInfo__desc),
                                         sensor_msgs_msg_dds__CameraInfo__desc);
  ASSERT_TRUE(got_image.valid() && got_info.valid());
  DepthFrame out;
  EXPECT_EQ(decode_depth_image(*got_image, *got_info, small_camera(), out), "");
  EXPECT_EQ(out.depth_m, frame.depth_m);
  EXPECT_EQ(out.stamp_s, 7.5);
  EXPECT_EQ(out.intrinsics.width_px, 4);
}

// A 16UC1 image (millimetres) of the small camera, in the given byte order.
struct Image16 {
  std::vector<std::uint8_t> data;
  std::string encoding = "16UC1";
  RosImage image{};
  RosCameraInfo info{};
  explicit Image16(bool big_endian) {
    const std::uint16_t mm[12] = {500, 1000, 0, 1250, 2000, 3500, 0, 750, 1500, 1500, 1500, 4000};
    for (std::uint16_t v : mm) {
      const std::uint8_t lo = v & 0xff, hi = v >> 8;
      data.push_back(big_endian ? hi : lo);
      data.push_back(big_endian ? lo : hi);
    }
    image.height = 3;
    image.width = 4;
    image.encoding = encoding.data();
    image.is_bigendian = big_endian ? 1 : 0;
    image.step = 8;
    image.data = {static_cast<std::uint32_t>(data.size()), static_cast<std::uint32_t>(data.size()),
                  data.data(), false};
    info.height = 3;
    info.width = 4;
    const CameraIntrinsics K = small_camera();
    const double k[9] = {K.fx_px, 0, K.cx_px, 0, K.fy_px, K.cy_px, 0, 0, 1};
    std::copy(std::begin(k), std::end(k), info.k);
  }
};

TEST(DepthImage, Decodes16BitMillimetresInEitherByteOrder) {
  for (bool big : {false, true}) {
    Image16 in(big);
    DepthFrame out;
    EXPECT_EQ(decode_depth_image(in.image, in.info, small_camera(), out), "") << big;
    EXPECT_EQ(out.depth_m, small_frame().depth_m) << big;
  }
}

TEST(DepthImage, BadImagesAreOneLineErrorsAndLeaveTheFrameAlone) {
  DepthImageWriter writer;
  RosImage image;
  RosCameraInfo info;
  const DepthFrame frame = small_frame();
  auto rejected = [&](const char* expected_words) {
    DepthFrame out;
    out.stamp_s = -3.0;
    const std::string e = decode_depth_image(image, info, small_camera(), out);
    EXPECT_NE(e.find(expected_words), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    EXPECT_EQ(out.stamp_s, -3.0);  // untouched
    EXPECT_TRUE(out.depth_m.empty());
    writer.fill(frame, "camera_optical", image, info);  // a good pair again
  };
  writer.fill(frame, "camera_optical", image, info);
  char rgb[] = "rgb8";
  image.encoding = rgb;
  rejected("encoding 'rgb8' (expected 32FC1 or 16UC1)");
  image.width = 5;
  rejected("5 x 3 (expected the camera's 4 x 3)");
  info.height = 2;
  rejected("camera info: 4 x 2 for a 4 x 3 depth image");
  image.step = 12;
  rejected("step 12 bytes (expected >= 16)");
  image.data._length -= 4;
  rejected("44 bytes of data (expected step x height = 48)");
  info.k[0] = 500.0;
  rejected("is not the configured camera's");
  info.k[4] = std::numeric_limits<double>::infinity();
  rejected("K not finite");
  reinterpret_cast<float*>(image.data._buffer)[5] = -0.25f;
  rejected("depth -0.25 m at pixel (1, 1)");
  image.header.stamp.nanosec = 2000000000u;
  rejected("nanosec");
  // NaN and +-Inf are no reading (REP 118): taken, as 0.
  reinterpret_cast<float*>(image.data._buffer)[0] = std::numeric_limits<float>::infinity();
  reinterpret_cast<float*>(image.data._buffer)[1] = -std::numeric_limits<float>::infinity();
  DepthFrame out;
  EXPECT_EQ(decode_depth_image(image, info, small_camera(), out), "");
  EXPECT_EQ(out.depth_m[0], 0.0f);
  EXPECT_EQ(out.depth_m[1], 0.0f);
  EXPECT_EQ(out.depth_m[3], 1.25f);
}

Isometry3 pose(double x, double y, double z, double yaw) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = Vec3(x, y, z);
  return T;
}

TEST(Trajectories, MultiDofRoundTripsThroughCdr) {
  const std::vector<PoseWaypoint> path = {{0.0, pose(0.0, -0.6, 1.2, 1.5)},
                                          {0.2, pose(0.01, -0.59, 1.2, 1.55)},
                                          {0.4, pose(0.02, -0.58, 1.21, 1.6)}};
  MultiDofTrajectoryWriter writer;
  RosMultiDofTrajectory msg;
  writer.fill(3.0, "world", "camera_body", path, msg);
  const Received<RosMultiDofTrajectory> got(
      serialize(msg, trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc),
      trajectory_msgs_msg_dds__MultiDOFJointTrajectory__desc);
  ASSERT_TRUE(got.valid());
  EXPECT_STREQ(got->header.frame_id, "world");
  EXPECT_STREQ(got->joint_names._buffer[0], "camera_body");
  std::vector<PoseWaypoint> out;
  EXPECT_EQ(decode_multidof_trajectory(*got, out), "");
  ASSERT_EQ(out.size(), path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_NEAR(out[i].time_s, path[i].time_s, 1e-9);
    EXPECT_TRUE(out[i].T_W_B.isApprox(path[i].T_W_B, 1e-12)) << i;
  }
}

TEST(Trajectories, BadMultiDofTrajectoriesAreRejected) {
  std::vector<PoseWaypoint> path = {{0.0, pose(0, 0, 1, 0)}, {0.2, pose(0.1, 0, 1, 0)}};
  MultiDofTrajectoryWriter writer;
  RosMultiDofTrajectory msg;
  std::vector<PoseWaypoint> out;
  writer.fill(1.0, "world", "body", {{0.2, pose(0, 0, 1, 0)}, {0.2, pose(0.1, 0, 1, 0)}}, msg);
  EXPECT_NE(decode_multidof_trajectory(msg, out).find("point 1: time_from_start 0.2 s"),
            std::string::npos);
  writer.fill(1.0, "world", "body", path, msg);
  msg.points._buffer[1].transforms._buffer[0].rotation.w = 2.0;
  EXPECT_NE(decode_multidof_trajectory(msg, out).find("point 1: pose: orientation quaternion"),
            std::string::npos);
  writer.fill(1.0, "world", "body", {}, msg);
  EXPECT_EQ(decode_multidof_trajectory(msg, out), "trajectory: no point");
  EXPECT_TRUE(out.empty());
}

TEST(Trajectories, JointTrajectoryRoundTripsAndMapsJointsByName) {
  const std::vector<std::string> names = {"j1", "j2", "j3"};
  const std::vector<JointWaypoint> path = {{0.0, {0.0, 0.5, -1.0}}, {0.5, {0.1, 0.4, -0.9}}};
  JointTrajectoryWriter writer;
  RosJointTrajectory msg;
  writer.fill(2.0, names, path, msg);
  const Received<RosJointTrajectory> got(
      serialize(msg, trajectory_msgs_msg_dds__JointTrajectory__desc),
      trajectory_msgs_msg_dds__JointTrajectory__desc);
  ASSERT_TRUE(got.valid());
  std::vector<JointWaypoint> out;
  // Read in another order: positions follow the names asked for.
  EXPECT_EQ(decode_joint_trajectory(*got, {"j3", "j1"}, out), "");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].positions, (std::vector<double>{-0.9, 0.1}));
  EXPECT_EQ(out[1].time_s, 0.5);
  EXPECT_EQ(decode_joint_trajectory(*got, {"j4"}, out), "joint trajectory: joint 'j4' missing");
  EXPECT_THROW(writer.fill(2.0, names, {{0.0, {1.0}}}, msg), std::invalid_argument);
}

TEST(JointState, MissingOrNonFiniteJointsAreRejected) {
  std::string a = "a", b = "b";
  char* names[] = {a.data(), b.data()};
  double q[] = {0.25, std::nan("")};
  RosJointState msg{};
  msg.name = {2, 2, names, false};
  msg.position = {2, 2, q, false};
  double t = 0.0;
  std::vector<double> out;
  EXPECT_EQ(decode_joint_state(msg, {"a"}, t, out), "");
  EXPECT_EQ(out, std::vector<double>{0.25});
  EXPECT_EQ(decode_joint_state(msg, {"b"}, t, out), "joint state: joint 'b' not finite");
  EXPECT_EQ(decode_joint_state(msg, {"c"}, t, out), "joint state: joint 'c' missing");
  msg.position._length = 1;
  EXPECT_EQ(decode_joint_state(msg, {"a"}, t, out), "joint state: 1 positions for 2 names");
}

}  // namespace
}  // namespace vantage::robot_io
