// Geometry types shared by sim/, the components and the tools.
//
// Frames and conventions (the one documented place):
// - World frame W: z up, metres.
// - Body frame B of a robot/camera mount (ROS REP 103): x forward, y left, z up. Scene files and
//   configs give body poses as position + rpy, R = Rz(yaw) * Ry(pitch) * Rx(roll).
// - Optical frame C of a camera: x right, y down, z forward (the pinhole convention). T_W_C maps
//   optical-frame points to world: p_W = T_W_C * p_C. T_W_C = T_W_B * T_B_C with the fixed
//   rotation R_B_C below (no offset between body and optical origin).
// Thread safety: plain values; free functions are pure.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <string>

namespace vantage {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Isometry3 = Eigen::Isometry3d;

// R = Rz(yaw) * Ry(pitch) * Rx(roll), angles in radians.
Mat3 rotation_from_rpy(double roll_rad, double pitch_rad, double yaw_rad);
// Inverse of rotation_from_rpy; pitch in [-pi/2, pi/2].
Vec3 rpy_from_rotation(const Mat3& R);
// Body pose from position (m, world) and rpy (rad).
Isometry3 make_pose(const Vec3& position_m, const Vec3& rpy_rad);

// Rotation from the optical frame C to the body frame B: columns are the optical axes in body
// coordinates (x_C = -y_B, y_C = -z_B, z_C = x_B).
const Mat3& R_B_C();
// Optical-frame pose from a body-frame pose, and back.
Isometry3 optical_from_body(const Isometry3& T_W_B);
Isometry3 body_from_optical(const Isometry3& T_W_C);

// Angle of the relative rotation between a and b, in [0, pi] radians.
double rotation_angle_rad(const Quat& a, const Quat& b);
// The same for rotation matrices (no conversion to quaternions: the hot path of valuations).
double rotation_angle_rad(const Mat3& R_a, const Mat3& R_b);
// Pose distance of the paper's eq. 1 in "meter-equivalents": |t_a - t_b| (m) +
// rotation_weight * angle(R_a, R_b) (rad). rotation_weight is 0.5 in the paper.
double pose_distance_me(const Isometry3& a, const Isometry3& b, double rotation_weight = 0.5);
// A lower bound of pose_distance_me over every roll of b about its optical axis: the translation
// plus rotation_weight * the angle between the optical axes (z of optical-frame poses). A robot
// that leaves the roll free travels at least this far to b.
double view_distance_me(const Isometry3& T_W_C_a, const Isometry3& T_W_C_b,
                        double rotation_weight = 0.5);

// True when every coefficient of the pose is finite and its rotation is orthonormal within tol.
bool is_valid_pose(const Isometry3& T, double tol = 1e-6);

// Rotation whose z axis (optical forward) points along `forward` (unit), with x axis
// (optical right) horizontal where possible, so a camera looking at a point keeps its image
// upright (world z projects to image "up"). Returns the optical-frame rotation R_W_C.
Mat3 look_rotation_optical(const Vec3& forward);

// Axis-aligned box [min, max] in world metres.
struct Aabb {
  Vec3 min_m = Vec3::Zero();
  Vec3 max_m = Vec3::Zero();
  bool contains(const Vec3& p, double margin_m = 0.0) const {
    return (p.array() >= min_m.array() - margin_m).all() &&
           (p.array() <= max_m.array() + margin_m).all();
  }
  Vec3 size_m() const { return max_m - min_m; }
  Vec3 center_m() const { return 0.5 * (min_m + max_m); }
};

}  // namespace vantage
