// A serial kinematic chain from the robot's base link to its camera link, as read from a URDF:
// the plain description that the arm model (kinematics, IK, collision) and the simulator's plant
// (dynamics) are both built from. Fixed joints are folded into the movable joints around them.
//
// Frames: link frame L_i of movable joint i is its URDF child link's frame; with
// T_Lp_Li(q_i) = T_parent_joint * motion(axis_J, q_i) and L_{-1} the base link frame,
// T_B_Li = T_B_L0(q_0) * ... * T_L(i-1)_Li(q_i). The camera body frame (x forward, y left, z up)
// is the camera link's frame: T_Ln_Cam = T_last_camera (n = last movable joint).
// Units: metres, radians, kilograms, seconds; SI for limits (rad/s, N m, N m s/rad).
// Thread safety: plain values.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/common/input_error.hpp"

namespace vantage::robot {

enum class JointType { kRevolute, kPrismatic };

// A collision or visual primitive in its link's frame. Sphere: radius size_m.x(). Cylinder:
// radius size_m.x(), length size_m.y(), along the shape frame's z, centred at its origin (URDF's
// convention). Box: full extents size_m, centred.
struct LinkShape {
  enum class Kind { kSphere, kCylinder, kBox };
  Kind kind = Kind::kSphere;
  Isometry3 T_L_S = Isometry3::Identity();  // shape frame in the link frame
  Vec3 size_m = Vec3::Zero();
};

// Mass properties in the link frame.
struct Inertial {
  double mass_kg = 0.0;
  Vec3 com_L = Vec3::Zero();
  Eigen::Matrix3d inertia_com_L = Eigen::Matrix3d::Zero();  // kg m^2 about the COM, link axes
};

struct ChainJoint {
  std::string name;        // the URDF joint
  std::string child_link;  // the URDF link this joint moves (frame L_i)
  JointType type = JointType::kRevolute;
  // Joint frame in the previous movable link's frame (the base link's for joint 0) at q = 0,
  // with the fixed joints between them folded in.
  Isometry3 T_parent_joint = Isometry3::Identity();
  Vec3 axis_J = Vec3::UnitZ();      // unit axis in the joint (= child link) frame
  double lower = 0.0, upper = 0.0;  // position limits, rad or m (lower <= upper)
  double velocity_limit = 0.0;      // rad/s or m/s (0: not given)
  double effort_limit = 0.0;        // N m or N (0: not given)
  double damping = 0.0;             // N m s/rad or N s/m
  // The child link and every link fixed to it (before the next movable joint), in L_i.
  Inertial inertial;
  std::vector<LinkShape> collision;
  std::vector<LinkShape> visual;
};

struct SerialChain {
  std::string robot_name;  // URDF <robot name>
  std::string source;      // the file it was read from (for messages)
  std::string base_link;   // the URDF root link
  std::string camera_link;
  // The base link and the links fixed to it, in the base link frame.
  Inertial base_inertial;
  std::vector<LinkShape> base_collision;
  std::vector<LinkShape> base_visual;
  std::vector<ChainJoint> joints;                   // movable joints, base to camera
  Isometry3 T_last_camera = Isometry3::Identity();  // camera link frame in the last L_i

  int dof() const { return static_cast<int>(joints.size()); }
};

// Bad robot description; the message is one line "<file>: <element>: <what is wrong>".
class RobotDescriptionError : public InputError {
 public:
  using InputError::InputError;
};

// Reads a URDF (urdfdom) and extracts the chain from its root link to `camera_link`. Throws
// RobotDescriptionError for an unreadable or malformed file, no link named camera_link, a
// branch of movable joints off the base-camera path (the robot is not one chain to the camera),
// a joint type other than revolute, prismatic or fixed (continuous, floating, planar: an arm's
// joints have limits), a missing or inverted limit (lower > upper), a zero axis, or a negative
// mass.
SerialChain load_urdf_chain(const std::filesystem::path& file,
                            const std::string& camera_link = "camera");
// The same from URDF text; `source` names it in messages.
SerialChain parse_urdf_chain(const std::string& urdf_xml, const std::string& source,
                             const std::string& camera_link = "camera");

}  // namespace vantage::robot
