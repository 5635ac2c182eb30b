// The robot model interface that every robot implements, simulated or real: the free-flying
// camera and URDF serial arms (the 7-DOF WAM). View selection, planning and execution work
// through it only.
//
// Frames: camera_body_pose() is the camera body frame B (x forward, y left, z up) in the world;
// camera_pose() the optical frame C (x right, y down, z forward), derived in one place
// (vantage::optical_from_body). Units: metres, radians; distances in meter-equivalents
// (camera translation in m + 0.5 * rotation angle in rad, the paper's eq. 1).
//
// Thread safety: models are immutable after construction; every method is const and may be
// called from any thread.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "vantage/common/geometry.hpp"

namespace vantage::robot {

// A robot configuration: the free-flyer's pose [x, y, z, qw, qx, qy, qz], the arm's joint
// angles, ... Its meaning and size (dof()) are the model's. At most kMaxConfigurationSize values,
// stored inline: making, copying and passing configurations never touches the heap (execution
// and the robot I/O path allocate nothing per step).
inline constexpr int kMaxConfigurationSize = 16;
using Configuration = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxConfigurationSize, 1>;

// Collision geometry: a union of spheres in the world frame (capsules are sampled as spheres).
struct CollisionSphere {
  Vec3 center_W = Vec3::Zero();
  double radius_m = 0.0;
};

class RobotModel {
 public:
  virtual ~RobotModel() = default;

  virtual std::string name() const = 0;
  // Number of coefficients of a configuration.
  virtual int configuration_size() const = 0;
  // True when q has the right size, finite entries and satisfies the model's own invariants
  // (e.g. a unit quaternion).
  virtual bool is_valid(const Configuration& q) const = 0;

  // Forward kinematics: camera body pose T_W_B for q. Precondition: is_valid(q).
  virtual Isometry3 camera_body_pose(const Configuration& q) const = 0;
  // Camera optical pose T_W_C.
  Isometry3 camera_pose(const Configuration& q) const {
    return optical_from_body(camera_body_pose(q));
  }

  // Distance between configurations in meter-equivalents: by default the paper's eq. 1 on the
  // camera poses. An override must stay symmetric, non-negative and zero for equal inputs.
  virtual double distance(const Configuration& a, const Configuration& b) const {
    return pose_distance_me(camera_body_pose(a), camera_body_pose(b), 0.5);
  }
  // Path from a (t = 0) to b (t = 1), t in [0, 1]: lerp + slerp for the free-flyer, joint-space
  // lerp for the arm. Continuous in t.
  virtual Configuration interpolate(const Configuration& a, const Configuration& b,
                                    double t) const = 0;

  // Length (meter-equivalents) of the camera's path along interpolate(a, b, .): what D_planmax
  // and D_map measure. Default distance(a, b), exact when eq. 1 grows linearly in t (lerp +
  // slerp); an arm integrates along its joint-space path.
  virtual double path_length(const Configuration& a, const Configuration& b) const {
    return distance(a, b);
  }
  // The parameter t in [0, 1] at which the camera has covered `fraction` (in [0, 1]) of
  // path_length(a, b) along interpolate(a, b, .). Default: t = fraction, exact when eq. 1 grows
  // linearly in t (lerp + slerp).
  virtual double parameter_at(const Configuration& /*a*/, const Configuration& /*b*/,
                              double fraction) const {
    return std::clamp(fraction, 0.0, 1.0);
  }
  // How many evenly spaced configurations of interpolate(a, b, t), t in (0, t_max], a collision
  // check of that motion needs against a map of voxel_size_m, so that no point of the collision
  // geometry moves farther than the model's check spacing between two of them. Default: one
  // voxel of camera motion in meter-equivalents (the free-flyer's sphere moves no farther).
  virtual int motion_check_steps(const Configuration& a, const Configuration& b, double t_max,
                                 double voxel_size_m) const {
    return std::max(1, static_cast<int>(std::ceil(distance(a, b) * t_max / voxel_size_m)));
  }

  // Static reachability: joint limits / workspace bounds (for the free-flyer, its sphere inside
  // the scene bounds). Does not look at obstacles.
  virtual bool within_bounds(const Configuration& q) const = 0;
  // Inverse kinematics: a configuration whose camera optical pose is T_W_C within tolerance,
  // starting the search at `seed` (ignored by models that need none); nullopt when the pose is
  // unreachable (an expected outcome, not an error). The result is within_bounds.
  virtual std::optional<Configuration> configuration_for_camera_pose(
      const Isometry3& T_W_C, const Configuration& seed) const = 0;
  // Eq. 1 from the optical pose T_W_C_from to the pose the robot takes for the view T_W_C_view
  // (what distance valuations rank by): the whole pose for a robot that takes T_W_C_view as
  // given; the optical axes' angle alone for one whose IK leaves the roll free.
  virtual double view_distance_me(const Isometry3& T_W_C_from, const Isometry3& T_W_C_view) const {
    return pose_distance_me(T_W_C_from, T_W_C_view, 0.5);
  }

  // Collision geometry at q, world frame; `out` is cleared and refilled (no allocation once it
  // has capacity).
  virtual void collision_spheres(const Configuration& q,
                                 std::vector<CollisionSphere>& out) const = 0;

  // The first fixed_sphere_count() spheres of collision_spheres belong to parts that never move
  // (an arm's base): they stand where the robot is mounted, on the floor or a table, and are
  // not checked against the map.
  virtual std::size_t fixed_sphere_count() const { return 0; }

  // True when two parts of the robot that are not allowed to touch overlap at q (an arm's
  // non-adjacent links). A rigid robot never is.
  virtual bool in_self_collision(const Configuration& /*q*/) const { return false; }

  // A uniformly random configuration within bounds (tests, sampling planners).
  virtual Configuration random_configuration(std::mt19937_64& rng) const = 0;
};

using RobotModelPtr = std::shared_ptr<const RobotModel>;

}  // namespace vantage::robot
