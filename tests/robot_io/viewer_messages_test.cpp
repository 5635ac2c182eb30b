// The viewer messages: the map mesh as a Marker TRIANGLE_LIST (frontier green) and the camera
// path as a Path, through Cyclone's serializer and reader path as an RViz-style viewer gets them.
#include "vantage/robot_io/viewer_messages.hpp"

#include <gtest/gtest.h>

#include "cdr.hpp"

namespace vantage::robot_io {
namespace {

mapping::LabeledMesh two_triangles() {
  mapping::LabeledMesh m;
  m.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5f}};
  m.vertex_colors = {{255, 0, 0}, {0, 0, 255}, {255, 255, 255}, {51, 102, 153}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  m.info.resize(2);
  m.info[1].label = mapping::TriangleLabel::kFrontier;
  return m;
}

TEST(MarkerWriter, TheMeshIsATriangleListWithTheFrontierGreen) {
  MarkerWriter writer;
  RosMarker msg;
  writer.fill(two_triangles(), 12.5, "world", msg);
  Received<RosMarker> got(serialize(msg, visualization_msgs_msg_dds__Marker__desc),
                          visualization_msgs_msg_dds__Marker__desc);
  ASSERT_TRUE(got.valid());
  EXPECT_EQ(got->type, 11);  // TRIANGLE_LIST
  EXPECT_EQ(got->action, 0);
  EXPECT_STREQ(got->header.frame_id, "world");
  EXPECT_STREQ(got->ns, "vantage_map");
  EXPECT_EQ(got->header.stamp.sec, 12);
  EXPECT_EQ(got->header.stamp.nanosec, 500000000u);
  EXPECT_EQ(got->pose.orientation.w, 1.0);
  EXPECT_EQ(got->scale.x, 1.0);
  ASSERT_EQ(got->points._length, 6u);
  ASSERT_EQ(got->colors._length, 6u);
  EXPECT_EQ(got->points._buffer[4].x, 1.0);
  EXPECT_EQ(got->points._buffer[4].z, 0.5);
  // Surface: the map's colors; frontier: green.
  EXPECT_FLOAT_EQ(got->colors._buffer[0].r, 1.0f);
  EXPECT_FLOAT_EQ(got->colors._buffer[1].b, 1.0f);
  for (int i = 3; i < 6; ++i) {
    EXPECT_EQ(got->colors._buffer[i].r, 0.0f);
    EXPECT_EQ(got->colors._buffer[i].g, 1.0f);
    EXPECT_EQ(got->colors._buffer[i].b, 0.0f);
  }
  EXPECT_STREQ(got->text, "");
  EXPECT_EQ(got->uv_coordinates._length, 0u);
}

TEST(PathWriter, KeepsTheNewestPosesInOrder) {
  PathWriter writer(2);
  for (int i = 0; i < 3; ++i) {
    Isometry3 T = Isometry3::Identity();
    T.translation() = Vec3(i, 0, 1);
    writer.add(1.0 + i, T);
  }
  EXPECT_EQ(writer.size(), 2u);
  RosPath msg;
  writer.fill(4.0, "map", msg);
  Received<RosPath> got(serialize(msg, nav_msgs_msg_dds__Path__desc), nav_msgs_msg_dds__Path__desc);
  ASSERT_TRUE(got.valid());
  EXPECT_STREQ(got->header.frame_id, "map");
  ASSERT_EQ(got->poses._length, 2u);
  EXPECT_EQ(got->poses._buffer[0].pose.position.x, 1.0);
  EXPECT_EQ(got->poses._buffer[1].pose.position.x, 2.0);
  EXPECT_EQ(got->poses._buffer[1].header.stamp.sec, 3);
  EXPECT_STREQ(got->poses._buffer[1].header.frame_id, "map");
}

}  // namespace
}  // namespace vantage::robot_io
