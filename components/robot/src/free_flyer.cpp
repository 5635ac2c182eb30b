#include "vantage/robot/free_flyer.hpp"

#include <cmath>
#include <stdexcept>

namespace vantage::robot {

FreeFlyer::FreeFlyer(FreeFlyerConfig config) : config_(config) {
  if (!(config_.radius_m > 0.0) || !std::isfinite(config_.radius_m)) {
    throw std::invalid_argument("FreeFlyer: radius_m must be > 0");
  }
  if (!((config_.bounds.size_m().array() > 2.0 * config_.radius_m).all())) {
    throw std::invalid_argument("FreeFlyer: bounds too small for the robot sphere");
  }
}

Configuration FreeFlyer::configuration_from_pose(const Isometry3& T_W_B) {
  Configuration q(7);
  const Quat r(T_W_B.linear());
  const Quat rn = r.normalized();
  q << T_W_B.translation(), rn.w(), rn.x(), rn.y(), rn.z();
  return q;
}

Isometry3 FreeFlyer::pose_from_configuration(const Configuration& q) {
  Isometry3 T = Isometry3::Identity();
  T.translation() = q.head<3>();
  T.linear() = Quat(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  return T;
}

bool FreeFlyer::is_valid(const Configuration& q) const {
  return q.size() == 7 && q.allFinite() && std::abs(q.tail<4>().norm() - 1.0) < 1e-6;
}

Isometry3 FreeFlyer::camera_body_pose(const Configuration& q) const {
  return pose_from_configuration(q);
}

Configuration FreeFlyer::interpolate(const Configuration& a, const Configuration& b,
                                     double t) const {
  const Quat qa(a[3], a[4], a[5], a[6]), qb(b[3], b[4], b[5], b[6]);
  Configuration q(7);
  const Quat r = qa.normalized().slerp(t, qb.normalized()).normalized();  // shortest arc
  q << (1.0 - t) * a.head<3>() + t * b.head<3>(), r.w(), r.x(), r.y(), r.z();
  return q;
}

bool FreeFlyer::within_bounds(const Configuration& q) const {
  return is_valid(q) && config_.bounds.contains(q.head<3>(), -config_.radius_m);
}

std::optional<Configuration> FreeFlyer::configuration_for_camera_pose(
    const Isometry3& T_W_C, const Configuration& /*seed*/) const {
  if (!is_valid_pose(T_W_C, 1e-6)) return std::nullopt;
  Configuration q = configuration_from_pose(body_from_optical(T_W_C));
  if (!within_bounds(q)) return std::nullopt;
  return q;
}

void FreeFlyer::collision_spheres(const Configuration& q, std::vector<CollisionSphere>& out) const {
  out.clear();
  out.push_back({q.head<3>(), config_.radius_m});
}

Configuration FreeFlyer::random_configuration(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Vec3 lo = config_.bounds.min_m.array() + config_.radius_m;
  const Vec3 hi = config_.bounds.max_m.array() - config_.radius_m;
  Vec3 p;
  for (int k = 0; k < 3; ++k) p[k] = lo[k] + unit(rng) * (hi[k] - lo[k]);
  Eigen::Vector4d v;
  do {
    for (int k = 0; k < 4; ++k) v[k] = normal(rng);
  } while (v.norm() < 1e-6);
  v.normalize();
  Configuration q(7);
  q << p, v;
  return q;
}

}  // namespace vantage::robot
