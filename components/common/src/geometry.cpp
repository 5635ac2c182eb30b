#include "vantage/common/geometry.hpp"

#include <algorithm>

namespace vantage {

Mat3 rotation_from_rpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 rpy_from_rotation(const Mat3& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin(p).
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Isometry3 make_pose(const Vec3& position_m, const Vec3& rpy_rad) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = rotation_from_rpy(rpy_rad.x(), rpy_rad.y(), rpy_rad.z());
  T.translation() = position_m;
  return T;
}

const Mat3& R_B_C() {
  static const Mat3 R = [] {
    Mat3 m;
    m.col(0) = -Vec3::UnitY();  // optical x (right) = body -y
    m.col(1) = -Vec3::UnitZ();  // optical y (down)  = body -z
    m.col(2) = Vec3::UnitX();   // optical z (fwd)   = body x
    return m;
  }();
  return R;
}

Isometry3 optical_from_body(const Isometry3& T_W_B) {
  Isometry3 T_W_C = T_W_B;
  T_W_C.linear() = T_W_B.linear() * R_B_C();
  return T_W_C;
}

Isometry3 body_from_optical(const Isometry3& T_W_C) {
  Isometry3 T_W_B = T_W_C;
  T_W_B.linear() = T_W_C.linear() * R_B_C().transpose();
  return T_W_B;
}

double rotation_angle_rad(const Quat& a, const Quat& b) {
  // angularDistance is 2 * atan2(|vec|, |w|) of a^-1 b: in [0, pi], robust near identity.
  return a.normalized().angularDistance(b.normalized());
}

double rotation_angle_rad(const Mat3& R_a, const Mat3& R_b) {
  // M = R_a^T R_b: cos = (tr M - 1) / 2, sin = |vee(M - M^T)| / 2; atan2 stays accurate near 0
  // and pi, where acos of the trace alone would not.
  const Mat3 M = R_a.transpose() * R_b;
  const double c = 0.5 * (M.trace() - 1.0);
  const double s = 0.5 * Vec3(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1)).norm();
  return std::atan2(s, c);
}

double pose_distance_me(const Isometry3& a, const Isometry3& b, double rotation_weight) {
  const double translation = (a.translation() - b.translation()).norm();
  return translation + rotation_weight * rotation_angle_rad(a.linear(), b.linear());
}

double view_distance_me(const Isometry3& T_W_C_a, const Isometry3& T_W_C_b,
                        double rotation_weight) {
  const double translation = (T_W_C_a.translation() - T_W_C_b.translation()).norm();
  const double c = std::clamp(T_W_C_a.linear().col(2).dot(T_W_C_b.linear().col(2)), -1.0, 1.0);
  return translation + rotation_weight * std::acos(c);
}

bool is_valid_pose(const Isometry3& T, double tol) {
  if (!T.matrix().allFinite()) return false;
  const Mat3 R = T.linear();
  if (!(R.transpose() * R).isApprox(Mat3::Identity(), tol)) return false;
  return std::abs(R.determinant() - 1.0) < tol * 10;
}

Mat3 look_rotation_optical(const Vec3& forward) {
  const Vec3 z = forward.normalized();
  // Optical y points down: choose x = z × up_world (right), so image "up" is world +z.
  Vec3 x = z.cross(Vec3::UnitZ());
  if (x.norm() < 1e-6) {
    // Looking straight up or down: any horizontal right vector will do; pick world +x/-x.
    x = z.cross(Vec3::UnitY());
  }
  x.normalize();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

}  // namespace vantage
