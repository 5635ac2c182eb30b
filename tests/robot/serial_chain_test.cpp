// load_urdf_chain / parse_urdf_chain: the shipped WAM and the arm6 fixture, and every kind of bad
// input giving a RobotDescriptionError whose one-line message names the file and the element.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "vantage/robot/serial_chain.hpp"

namespace vantage::robot {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(VANTAGE_SOURCE_DIR) / relative;
}

// The message of the RobotDescriptionError that parsing `xml` throws ("" when none).
std::string parse_error(const std::string& xml, const std::string& camera = "camera") {
  try {
    parse_urdf_chain(xml, "bad.urdf", camera);
  } catch (const RobotDescriptionError& e) {
    return e.what();
  }
  return "";
}

// A two-joint arm; `extra` goes inside <robot>, `j2` replaces the second joint's attributes.
std::string two_joint_arm(
    const std::string& extra = "", const std::string& j2_type = "revolute",
    const std::string& j2_limit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>",
    const std::string& camera_geometry = "<box size=\"0.02 0.05 0.02\"/>") {
  return R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"><collision><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision></link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <link name="l1"/>
  <joint name="j2" type=")" +
         j2_type + R"(">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    )" + j2_limit +
         R"(
  </joint>
  <link name="l2"/>
  <joint name="cam_joint" type="fixed"><parent link="l2"/><child link="camera"/><origin xyz="0.2 0 0"/></joint>
  <link name="camera"><collision><geometry>)" +
         camera_geometry + R"(</geometry></collision></link>
)" + extra +
         "</robot>\n";
}

TEST(SerialChain, LoadsTheWam) {
  const SerialChain c = load_urdf_chain(source_path("config/robots/wam7.urdf"));
  EXPECT_EQ(c.robot_name, "wam7");
  EXPECT_EQ(c.base_link, "wam_base");
  EXPECT_EQ(c.camera_link, "camera");
  ASSERT_EQ(c.dof(), 7);
  const double lower[] = {-2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0};
  const double upper[] = {2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0};
  for (int i = 0; i < 7; ++i) {
    const ChainJoint& j = c.joints[static_cast<std::size_t>(i)];
    EXPECT_EQ(j.name, "wam_j" + std::to_string(i + 1));
    EXPECT_EQ(j.child_link, "wam_link" + std::to_string(i + 1));
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_TRUE(j.axis_J.isApprox(Vec3::UnitZ()));
    EXPECT_DOUBLE_EQ(j.lower, lower[i]);
    EXPECT_DOUBLE_EQ(j.upper, upper[i]);
    EXPECT_GT(j.velocity_limit, 0.0);
    EXPECT_GT(j.effort_limit, 0.0);
    EXPECT_GT(j.damping, 0.0);
    EXPECT_FALSE(j.collision.empty());
    EXPECT_EQ(j.collision.size(), j.visual.size());
  }
  EXPECT_FALSE(c.base_collision.empty());
  // J3's origin: 0.55 m along link 2's -y, rotated +pi/2 about x.
  EXPECT_TRUE(c.joints[2].T_parent_joint.translation().isApprox(Vec3(0, -0.55, 0)));
  // Hand and camera are folded into joint 7's link: 3 shapes (flange, hand, camera box).
  EXPECT_EQ(c.joints[6].collision.size(), 3u);
  // The camera 0.15 m beyond the flange along link 7's z, its x (forward) = link 7's z.
  EXPECT_TRUE(c.T_last_camera.translation().isApprox(Vec3(0, 0, 0.15), 1e-12));
  EXPECT_TRUE(c.T_last_camera.linear().col(0).isApprox(Vec3::UnitZ(), 1e-12));
  // Inertials: link 7, the hand and the camera folded together (their masses add up; the COM
  // lies between the flange and the camera).
  EXPECT_GT(c.joints[6].inertial.mass_kg, 1.0);
  EXPECT_GT(c.joints[6].inertial.com_L.z(), 0.0);
  EXPECT_LT(c.joints[6].inertial.com_L.z(), 0.15);
  EXPECT_GT(c.joints[6].inertial.inertia_com_L.trace(), 0.0);
  EXPECT_GT(c.base_inertial.mass_kg, 0.0);
}

TEST(SerialChain, FoldsFixedLinksWithTheParallelAxisTheorem) {
  // l2 carries 1 kg at its origin; a fixed child 0.2 m along x carries 3 kg (point masses with a
  // small inertia of their own, the child rotated 90 degrees about z).
  const std::string xml = R"(<?xml version="1.0"?>
<robot name="fold">
  <link name="base"/>
  <joint name="j1" type="prismatic"><parent link="base"/><child link="l1"/><axis xyz="0 0 2"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
    <collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <joint name="f" type="fixed"><parent link="l1"/><child link="camera"/><origin xyz="0.2 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <link name="camera"><inertial><origin xyz="0 0 0"/><mass value="3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
</robot>)";
  const SerialChain c = parse_urdf_chain(xml, "fold.urdf");
  ASSERT_EQ(c.dof(), 1);
  EXPECT_EQ(c.joints[0].type, JointType::kPrismatic);
  EXPECT_TRUE(c.joints[0].axis_J.isApprox(Vec3::UnitZ()));  // normalized
  const Inertial& in = c.joints[0].inertial;
  EXPECT_DOUBLE_EQ(in.mass_kg, 4.0);
  EXPECT_TRUE(in.com_L.isApprox(Vec3(0.15, 0, 0)));
  // About the COM: own inertias (the child's x and y swapped by the rotation) + m d^2 terms
  // (d = 0.15 and 0.05 along x: adds 1 * 0.0225 + 3 * 0.0025 = 0.03 about y and z).
  Mat3 expected = Mat3::Zero();
  expected.diagonal() << 0.01 + 0.02, 0.02 + 0.01 + 0.03, 0.03 + 0.03 + 0.03;
  EXPECT_TRUE(in.inertia_com_L.isApprox(expected, 1e-12)) << in.inertia_com_L;
  EXPECT_TRUE(c.T_last_camera.translation().isApprox(Vec3(0.2, 0, 0)));
}

TEST(SerialChain, LoadsTheArm6Fixture) {
  const SerialChain c = load_urdf_chain(source_path("tests/robot/data/arm6.urdf"));
  EXPECT_EQ(c.robot_name, "arm6");
  ASSERT_EQ(c.dof(), 6);
  EXPECT_TRUE(c.joints[1].axis_J.isApprox(Vec3::UnitY()));
  EXPECT_EQ(c.joints[5].child_link, "wrist_3_link");
  EXPECT_EQ(c.joints[5].collision.size(), 2u);  // flange + camera box
}

TEST(SerialChain, ParsesTheTwoJointFixture) {
  const SerialChain c = parse_urdf_chain(two_joint_arm(), "two.urdf");
  ASSERT_EQ(c.dof(), 2);
  EXPECT_EQ(c.source, "two.urdf");
  EXPECT_TRUE(c.T_last_camera.translation().isApprox(Vec3(0.2, 0, 0)));
  ASSERT_EQ(c.joints[1].collision.size(), 1u);
  EXPECT_EQ(c.joints[1].collision[0].kind, LinkShape::Kind::kBox);
  EXPECT_EQ(c.base_collision[0].kind, LinkShape::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(c.base_collision[0].size_m.x(), 0.05);
  EXPECT_DOUBLE_EQ(c.base_collision[0].size_m.y(), 0.1);
}

TEST(SerialChain, UnreadableFileNamesTheFile) {
  try {
    load_urdf_chain("/nonexistent/dir/arm.urdf");
    FAIL() << "no exception";
  } catch (const RobotDescriptionError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("/nonexistent/dir/arm.urdf: file: "));
  }
}

TEST(SerialChain, MalformedXml) {
  const std::string m = parse_error("<robot name='x'><link name='a'></robot");
  EXPECT_THAT(m, HasSubstr("bad.urdf: robot: malformed URDF"));
  EXPECT_EQ(m.find('\n'), std::string::npos);
}

TEST(SerialChain, NoCameraLink) {
  EXPECT_EQ(parse_error(two_joint_arm(), "tool"), "bad.urdf: link 'tool': not found");
}

TEST(SerialChain, BranchingChain) {
  const std::string branch =
      R"(<joint name="jx" type="revolute"><parent link="l1"/><child link="side"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint><link name="side"/>)";
  const std::string m = parse_error(two_joint_arm(branch));
  EXPECT_THAT(m, HasSubstr("bad.urdf: link 'l1': two movable child joints ('j2', 'jx'): not one "
                           "chain to the camera"));
  // A movable joint below a fixed side link is a branch too.
  const std::string fixed_then_movable =
      R"(<joint name="fx" type="fixed"><parent link="l1"/><child link="mount"/></joint><link name="mount"/>
    <joint name="jy" type="prismatic"><parent link="mount"/><child link="slider"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint><link name="slider"/>)";
  EXPECT_THAT(parse_error(two_joint_arm(fixed_then_movable)),
              HasSubstr("bad.urdf: link 'mount': movable child joint 'jy' is off the path"));
  // A fixed side branch is folded, not an error.
  const std::string fixed_side =
      R"(<joint name="fx" type="fixed"><parent link="l1"/><child link="mount"/><origin xyz="0 0 0.1"/></joint>
    <link name="mount"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>)";
  const SerialChain c = parse_urdf_chain(two_joint_arm(fixed_side), "ok.urdf");
  ASSERT_EQ(c.joints[0].collision.size(), 1u);
  EXPECT_TRUE(c.joints[0].collision[0].T_L_S.translation().isApprox(Vec3(0, 0, 0.1)));
}

TEST(SerialChain, InvertedLimits) {
  EXPECT_EQ(parse_error(two_joint_arm(
                "", "revolute", R"(<limit lower="1.2" upper="0.5" effort="1" velocity="1"/>)")),
            "bad.urdf: joint 'j2': lower limit 1.2 above upper 0.5");
}

TEST(SerialChain, ContinuousAndOtherJointTypes) {
  EXPECT_THAT(parse_error(two_joint_arm("", "continuous", "")),
              HasSubstr("bad.urdf: joint 'j2': continuous joint not supported"));
  EXPECT_THAT(parse_error(two_joint_arm("", "floating", "")),
              HasSubstr("bad.urdf: joint 'j2': floating joint not supported"));
}

TEST(SerialChain, MissingLimitAndZeroAxis) {
  // urdfdom itself refuses a revolute joint without limits; the message names the file.
  EXPECT_THAT(parse_error(two_joint_arm("", "revolute", "")),
              AllOf(HasSubstr("bad.urdf: "), Not(HasSubstr("\n"))));
  const std::string zero_axis = R"(<?xml version="1.0"?>
<robot name="z"><link name="base"/>
  <joint name="j" type="revolute"><parent link="base"/><child link="camera"/><axis xyz="0 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint><link name="camera"/></robot>)";
  EXPECT_EQ(parse_error(zero_axis), "bad.urdf: joint 'j': zero axis");
}

TEST(SerialChain, MeshGeometry) {
  EXPECT_EQ(parse_error(two_joint_arm("", "revolute",
                                      R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)",
                                      R"(<mesh filename="package://x/cam.stl"/>)")),
            "bad.urdf: link 'camera': collision: mesh geometry not supported, use primitives");
}

TEST(SerialChain, NegativeMass) {
  const std::string xml = R"(<?xml version="1.0"?>
<robot name="m"><link name="base"/>
  <joint name="j" type="revolute"><parent link="base"/><child link="camera"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="camera"><inertial><mass value="-1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link></robot>)";
  EXPECT_THAT(parse_error(xml), HasSubstr("bad.urdf: link 'camera': negative"));
}

TEST(SerialChain, NoMovableJoint) {
  const std::string xml = R"(<?xml version="1.0"?>
<robot name="r"><link name="base"/>
  <joint name="f" type="fixed"><parent link="base"/><child link="camera"/></joint><link name="camera"/></robot>)";
  EXPECT_THAT(parse_error(xml), HasSubstr("bad.urdf: link 'camera': no movable joint"));
}

}  // namespace
}  // namespace vantage::robot
