// A serial arm read from a URDF (SerialChain): forward kinematics and the camera Jacobian,
// joint-space interpolation, IK with the roll about the optical axis free, and sphere collision
// geometry with self-collision checks. The shipped arm is the 7-DOF WAM
// (config/robots/wam7.urdf).
//
// Configuration: the joint positions q (rad for revolute, m for prismatic joints), in chain
// order (SerialChain::joints). Links: index 0 is the base link (and the links fixed to it),
// index i + 1 the child link of movable joint i (and the links fixed to it).
//
// Frames: the base link frame sits at T_W_base in the world; link frames are the URDF child link
// frames of the movable joints; the camera body frame B is the URDF camera link's frame
// (x forward, y left, z up), the optical frame C follows from it (vantage::optical_from_body).
//
// Thread safety: immutable after construction; every method is const, keeps no mutable state and
// may be called from any thread. Scratch memory lives on the caller's stack or in caller-owned
// outputs.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "vantage/robot/robot_model.hpp"
#include "vantage/robot/serial_chain.hpp"

namespace vantage::robot {

struct SerialArmConfig {
  // The base link frame in the world.
  Isometry3 T_W_base = Isometry3::Identity();
  // Added to the radius of every collision sphere (m): the margin against the map.
  double sphere_padding_m = 0.01;
  // The farthest any point of the collision geometry may move between two collision checks of a
  // motion (m); motion_check_steps uses min(check_spacing_m, 0.5 * voxel_size_m).
  double check_spacing_m = 0.01;
  // Spheres of two non-adjacent links collide when they overlap by more than this (m): the
  // padding protects against the map, self-collision tolerates it (2 x sphere_padding_m: the
  // unpadded spheres may touch).
  double self_collision_margin_m = 0.02;
  // Link pairs never checked against each other, by URDF link name: the base link, a movable
  // joint's child link, or the camera link (which names the last link).
  std::vector<std::pair<std::string, std::string>> self_collision_ignored_links;
  // Also never check the non-adjacent link pairs whose spheres already collide at the reference
  // configuration (q = 0 clamped into the limits): parts that touch by construction, such as a
  // forearm and the wrist hub beyond a short wrist link (MoveIt's "default" collision pairs).
  bool ignore_pairs_colliding_at_reference = true;

  // Inverse kinematics (5-D task: camera position and optical axis direction).
  double ik_position_tolerance_m = 1e-4;
  double ik_direction_tolerance_rad = 1e-3;
  int ik_max_iterations = 60;  // Levenberg-Marquardt iterations per attempt
  int ik_restarts = 30;        // attempts after the seeded one, from deterministic random starts
  // Solutions in self-collision are rejected and the search goes on (restarts): what view
  // selection wants (the run config turns it on); off, IK is pure kinematics.
  bool ik_avoids_self_collision = false;
  // A solution is turned about the optical axis back to the seed camera's roll where the limits
  // allow: the roll is free for the task, but eq. 1 counts every turn of the camera. An arm
  // whose last joint rolls the camera turns that joint alone; another arm refines the full pose.
  bool ik_keeps_seed_roll = false;
  double ik_max_step_rad = 0.5;  // largest joint change per iteration (rad or m)
  // Weight of the direction error (m per rad) against the position error in the LM objective.
  double ik_direction_weight_m = 0.5;

  // path_length integrates the camera path on pieces over which no joint moves more than this
  // (rad or m).
  double path_piece_max_joint_step = 0.05;
};

// A collision sphere in its link's frame (radius padded).
struct LinkSphere {
  Vec3 center_L = Vec3::Zero();
  double radius_m = 0.0;
};

class SerialArm final : public RobotModel {
 public:
  // Geometric Jacobian of the camera body origin, world frame: rows 0-2 linear velocity (m/s),
  // rows 3-5 angular velocity (rad/s), one column per joint.
  using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

  // Camera pose error of an IK candidate: position (m) and angle between optical axes (rad).
  struct CameraPoseError {
    double position_m = 0.0;
    double direction_rad = 0.0;
  };

  // Throws std::invalid_argument for a chain without joints, an inverted limit, a non-unit axis,
  // a non-finite or negative config value, or an unknown link in self_collision_ignored_links.
  SerialArm(SerialChain chain, SerialArmConfig config = {});
  // load_urdf_chain + the constructor; throws RobotDescriptionError or std::invalid_argument.
  static std::shared_ptr<const SerialArm> from_urdf(const std::filesystem::path& file,
                                                    const std::string& camera_link = "camera",
                                                    SerialArmConfig config = {});

  // ---- RobotModel
  std::string name() const override { return chain_.robot_name; }
  int configuration_size() const override { return chain_.dof(); }
  // Right size and finite (limits are within_bounds's business).
  bool is_valid(const Configuration& q) const override;
  // T_W_B = T_W_base * T_base_Ln(q) * T_last_camera. No allocation.
  Isometry3 camera_body_pose(const Configuration& q) const override;
  // Joint-space lerp.
  Configuration interpolate(const Configuration& a, const Configuration& b,
                            double t) const override;
  // Camera path length (meter-equivalents) along the joint lerp: eq. 1 summed over pieces no
  // joint moves more than config.path_piece_max_joint_step on.
  double path_length(const Configuration& a, const Configuration& b) const override;
  // The t at which the camera has covered `fraction` of path_length(a, b): the same pieces,
  // linear within a piece (so parameter_at is consistent with path_length and monotonic).
  double parameter_at(const Configuration& a, const Configuration& b,
                      double fraction) const override;
  // ceil(bound on the displacement of any collision-sphere point (and the camera origin) over
  // t in [0, t_max] / min(check_spacing_m, 0.5 * voxel_size_m)), at least 1. The bound is
  // sum_i |dq_i| * t_max * reach_i (revolute: reach_i bounds the distance from joint i's axis to
  // any sphere surface of the links it moves, over all configurations; prismatic: 1).
  int motion_check_steps(const Configuration& a, const Configuration& b, double t_max,
                         double voxel_size_m) const override;
  // Valid and lower_i <= q_i <= upper_i (inclusive).
  bool within_bounds(const Configuration& q) const override;
  // IK on the camera position and optical axis (roll about the optical axis free), seeded from
  // `seed` (clamped into the limits; the middle of the limits when seed is not valid), then from
  // deterministic pseudo-random starts derived from the target and the seed, so the same call
  // always gives the same result. A camera position farther from joint 0's origin than the
  // chain reaches is answered at once. The result is within limits and meets
  // ik_position_tolerance_m and ik_direction_tolerance_rad, checked by FK, and is free of
  // self-collision when config.ik_avoids_self_collision; nullopt otherwise.
  std::optional<Configuration> configuration_for_camera_pose(
      const Isometry3& T_W_C, const Configuration& seed) const override;
  // The roll is free (IK solves for the position and optical axis): vantage::view_distance_me.
  double view_distance_me(const Isometry3& T_W_C_from, const Isometry3& T_W_C_view) const override {
    return vantage::view_distance_me(T_W_C_from, T_W_C_view, 0.5);
  }
  // Every link's spheres in the world at q (link order). No allocation once `out` has capacity.
  void collision_spheres(const Configuration& q, std::vector<CollisionSphere>& out) const override;
  // The base link's spheres (the first ones): the base is mounted and does not move.
  std::size_t fixed_sphere_count() const override { return link_spheres_.front().size(); }
  // Any sphere of link i overlapping (by more than self_collision_margin_m) a sphere of link j,
  // |i - j| >= 2, pair not ignored.
  bool in_self_collision(const Configuration& q) const override;
  // Uniform within the joint limits.
  Configuration random_configuration(std::mt19937_64& rng) const override;

  // ---- Kinematics
  int dof() const { return chain_.dof(); }
  int link_count() const { return chain_.dof() + 1; }
  const SerialChain& chain() const { return chain_; }
  const SerialArmConfig& config() const { return config_; }
  // The URDF link that names link `link` (0: base link, i + 1: joint i's child link).
  const std::string& link_name(int link) const;
  const Configuration& lower_limits() const { return lower_; }
  const Configuration& upper_limits() const { return upper_; }
  // q clamped into the joint limits.
  Configuration clamp_to_limits(const Configuration& q) const;

  // Link frames in the world at q: T_W_L[0] = T_W_base, T_W_L[i + 1] = joint i's link.
  // No allocation once T_W_L has capacity.
  void link_poses(const Configuration& q, std::vector<Isometry3>& T_W_L) const;
  // The camera Jacobian at q (see Jacobian). The second form resizes J only when needed.
  Jacobian camera_jacobian(const Configuration& q) const;
  void camera_jacobian(const Configuration& q, Jacobian& J) const;
  // Position and optical axis error of q's camera against the optical pose T_W_C.
  CameraPoseError camera_pose_error(const Configuration& q, const Isometry3& T_W_C) const;

  // ---- Collision geometry
  // Link `link`'s spheres in its own frame, padded (empty for a link without collision shapes).
  const std::vector<LinkSphere>& link_spheres(int link) const {
    return link_spheres_[static_cast<std::size_t>(link)];
  }
  // True when links a and b are checked against each other by in_self_collision.
  bool self_collision_checked(int link_a, int link_b) const;
  // The displacement bound of motion_check_steps per unit joint motion: reach of joint i (m/rad
  // or m/m).
  const std::vector<double>& joint_reach_m() const { return reach_; }

 private:
  // Per joint, precomputed for the FK: with R0 = T_parent_joint.linear(),
  // R0 * Rot(axis, q) = R0 * cos q + R0_K * sin q + R0_aa * (1 - cos q).
  struct JointKinematics {
    Mat3 R0, R0_K, R0_aa;
    Vec3 p0;
    Vec3 axis;  // unit, joint frame
    bool prismatic = false;
  };
  // Link i + 1's rotation and translation in the world from link i's (R, p).
  void step(int joint, double q, Mat3& R, Vec3& p) const;
  // FK of the camera; optionally joint axes / origins (world) for the Jacobian.
  void camera_fk(const double* q, Mat3& R_W_B, Vec3& p_W_B, Vec3* axes_W, Vec3* origins_W) const;
  // FK and the camera Jacobian in one pass; J must have dof() columns.
  void camera_fk_jacobian(const double* q, Jacobian& J, Mat3& R_W_B, Vec3& p_W_B) const;
  // World spheres of every link into out (link order); out must hold sphere_count_ entries.
  void world_spheres(const Configuration& q, CollisionSphere* out) const;
  // Turns q (in/out), a solution for T_W_C, about the optical axis so that the camera's body y
  // axis comes as close to y_ref_W as the limits allow: with a roll joint by that joint alone
  // (exact: nothing else moves), otherwise by a full-pose IK from q. True when q changed (and,
  // for the full-pose IK, met the tolerances).
  bool align_roll(Configuration& q, const Isometry3& T_W_C, const Vec3& y_ref_W) const;

  SerialChain chain_;
  SerialArmConfig config_;
  std::vector<JointKinematics> kin_;
  Mat3 R_W_base_;
  Vec3 p_W_base_;
  Mat3 R_last_camera_;
  Vec3 p_last_camera_;
  Configuration lower_, upper_;
  std::vector<std::vector<LinkSphere>> link_spheres_;  // per link, link frame
  std::vector<int> sphere_begin_;                      // link -> first index, size links + 1
  int sphere_count_ = 0;
  std::vector<LinkSphere> link_bound_;  // per link: a sphere enclosing its spheres (link frame)
  std::vector<char> ignored_;           // link_count^2: pair never checked
  std::vector<double> reach_;           // per joint
  double camera_reach_m_ = 0.0;         // the camera stays this close to joint 0's origin
  // The last joint, when it is revolute about the camera's optical axis through the camera (the
  // WAM's wrist roll): turning it only rolls the camera, by roll_joint_sign_ per radian.
  bool has_roll_joint_ = false;
  double roll_joint_sign_ = 1.0;
  Vec3 joint0_origin_W_ = Vec3::Zero();
};

}  // namespace vantage::robot
