// The free-flying camera (paper §7: a small spherical robot, an approximation to a quadcopter).
// Configuration: the camera body pose as [x, y, z, qw, qx, qy, qz] (metres; unit quaternion
// R_W_B). Collision geometry: one sphere at the camera origin. Thread safety: immutable.
#pragma once

#include "vantage/robot/robot_model.hpp"

namespace vantage::robot {

struct FreeFlyerConfig {
  Aabb bounds;            // the sphere must stay inside, world metres
  double radius_m = 0.1;  // collision sphere radius
};

class FreeFlyer final : public RobotModel {
 public:
  // Throws std::invalid_argument for a non-positive radius or bounds too small for the sphere.
  explicit FreeFlyer(FreeFlyerConfig config);

  static Configuration configuration_from_pose(const Isometry3& T_W_B);
  static Isometry3 pose_from_configuration(const Configuration& q);

  std::string name() const override { return "free_flyer"; }
  int configuration_size() const override { return 7; }
  bool is_valid(const Configuration& q) const override;
  Isometry3 camera_body_pose(const Configuration& q) const override;
  Configuration interpolate(const Configuration& a, const Configuration& b,
                            double t) const override;
  bool within_bounds(const Configuration& q) const override;
  std::optional<Configuration> configuration_for_camera_pose(
      const Isometry3& T_W_C, const Configuration& seed) const override;
  void collision_spheres(const Configuration& q, std::vector<CollisionSphere>& out) const override;
  Configuration random_configuration(std::mt19937_64& rng) const override;

  const FreeFlyerConfig& config() const { return config_; }

 private:
  FreeFlyerConfig config_;
};

}  // namespace vantage::robot
