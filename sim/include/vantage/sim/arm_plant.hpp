// The simulated arm: a Simbody multibody model of a robot::SerialChain with a fixed base, gravity
// and joint damping, driven by a joint-space computed-torque controller that tracks a reference
// trajectory. The camera renders from the plant's realized state, not from the reference.
//
// Model: one Simbody body per movable joint (Pin for revolute, Slider for prismatic), body frame
// = link frame L_i, mass properties from the link's Inertial; joint 0 is mobilized from Ground at
// T_W_base * T_parent_joint (the base is welded to the world, its mass plays no part). Gravity
// acts along -z of the world. Joint damping (ChainJoint::damping) is a viscous mobility force.
// No joint-limit stops and no collisions: the reference must respect the limits.
//
// Controller (sampled every control_period_s, torques held between samples), computed torque
// with the plant's own model (Simbody inverse dynamics):
//   qdd_cmd = kd (qd_ref - qd) + c kp (q_ref - q)        (qdd_ref = 0: piecewise-linear reference)
//   tau     = bias + s M(q) qdd_cmd,   bias = C(q, qd) - g(q) + damping * qd
// c = 1 unless the catch-up velocity (kp / kd) |q_ref - q| of some joint exceeds its
// velocity_limit, then the largest c in (0, 1] that respects every limit (a large error is closed
// at bounded speed). s = 1 unless a joint would exceed its effort_limit, then the largest s in
// [0, 1] that keeps every joint within its limit (the commanded acceleration keeps its direction
// in joint space); a joint whose bias alone exceeds its limit is clamped. Limits of 0 (not given
// in the URDF) are not enforced.
// Integration: fixed-step classical Runge-Kutta 4 on (q, qd), at most step_s and at most
// 0.5 / (fastest damping decay rate of the chain) so that heavily damped light links stay stable,
// shortened so that an integer number of steps fills each control period.
//
// Units: metres, radians, seconds, kilograms; generalized forces in N m (revolute) or N
// (prismatic). Joint vectors q, qd are ordered as SerialChain::joints.
// Thread safety: none; one thread at a time, const methods included (they use scratch state).
// The header includes no Simbody header, so callers may be compiled with or without NDEBUG.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/robot/serial_chain.hpp"

namespace vantage::sim {

struct ArmPlantConfig {
  // Upper bound on the fixed RK4 step, s; at most control_period_s. The controller acts between
  // steps, so only the joint damping makes the ODE stiff, and the plant shortens the step itself
  // where it does (integrator_step_bound_s()). On the WAM, 1 ms gives the camera pose of
  // 0.125 ms steps to 1e-11 m; 0.5 ms keeps a margin for other chains.
  double step_s = 0.5e-3;
  // Controller sample period (zero-order hold on the torques), s.
  double control_period_s = 1e-3;
  // Computed-torque gains of the error dynamics e'' + kd e' + kp e = 0: kp = w_n^2, kd = 2 zeta
  // w_n; the defaults are w_n = 40 rad/s, zeta = 1. Both >= 0; kd * control_period_s <= 0.5 and
  // kp * control_period_s^2 <= 0.1 keep the sampled loop well inside its stability region.
  double kp_per_s2 = 1600.0;
  double kd_per_s = 80.0;
  // Magnitude of gravity along -z of the world, m/s^2 (>= 0).
  double gravity_mps2 = 9.81;
};

// Counters since construction, reset() or reset_stats(), over control samples.
struct ArmPlantStats {
  std::int64_t control_steps = 0;
  // Control samples in which the effort limits scaled the command down (s < 1) or clamped it.
  std::int64_t saturated_steps = 0;
  // Max over samples and limited joints of |bias + M qdd_cmd| / effort_limit, the command before
  // the effort scaling (> 1: the controller asked for more than a joint has; the applied torque
  // never exceeds the limit).
  double max_effort_ratio = 0.0;
  // Max over samples and joints of |q_ref - q|, rad or m (at each sample and at the end of each
  // advance()).
  double max_tracking_error = 0.0;
};

class ArmPlant {
 public:
  // Builds the model; the plant starts at rest at q = 0, time 0. Throws std::invalid_argument
  // (one line) for a bad config (non-finite or non-positive step or period, step_s >
  // control_period_s, negative or too large gains, negative gravity), a bad chain (no joints, a
  // negative or non-finite mass, limit (effort, velocity) or damping, a non-physical inertia, a
  // zero axis, a singular joint-space inertia at q = 0) or an invalid T_W_base.
  ArmPlant(const robot::SerialChain& chain, const Isometry3& T_W_base,
           const ArmPlantConfig& config = {});
  ~ArmPlant();
  ArmPlant(ArmPlant&&) noexcept;
  ArmPlant& operator=(ArmPlant&&) noexcept;
  ArmPlant(const ArmPlant&) = delete;
  ArmPlant& operator=(const ArmPlant&) = delete;

  int dof() const;
  const ArmPlantConfig& config() const;
  // The integrator step bound in use: config().step_s, or less for a stiff chain, s.
  double integrator_step_bound_s() const;

  // At rest at q (dof() entries), time 0, statistics cleared. Throws std::invalid_argument for a
  // wrong size or a non-finite entry.
  void reset(const Eigen::VectorXd& q);

  // Integrates duration_s of simulated time while the controller tracks the reference
  // q_ref(t) = q_from + (t - t0) / duration_s * (q_to - q_from) (feed-forward velocity
  // (q_to - q_from) / duration_s, acceleration 0); afterwards the state is the realized one
  // (in general not exactly q_to). duration_s == 0 does nothing. Throws std::invalid_argument
  // for wrong sizes, non-finite entries or a negative / non-finite duration, and
  // std::runtime_error if the simulation diverged (non-finite state).
  void advance(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to, double duration_s);

  // Realized state: joint positions (rad or m), velocities (rad/s or m/s), the torques applied
  // during the last control period (N m or N; zero after reset()), simulated time (s).
  const Eigen::VectorXd& positions() const;
  const Eigen::VectorXd& velocities() const;
  const Eigen::VectorXd& torques() const;
  double time_s() const;

  // Camera body frame in the world from the realized state: T_W_Ln * T_last_camera.
  Isometry3 camera_body_pose() const;
  // The same kinematics at joint positions q (velocities play no part); for the reference.
  Isometry3 camera_body_pose_at(const Eigen::VectorXd& q) const;
  // Link frames in the world from the realized state: T_W_L[0] = T_W_base, T_W_L[i + 1] = the
  // link of joint i. Resizes T_W_L to dof() + 1.
  void link_poses(std::vector<Isometry3>& T_W_L) const;

  const ArmPlantStats& stats() const;
  void reset_stats();

  // Diagnostics (allocate; not for a loop). The generalized forces that hold the arm at rest at
  // q against gravity (-g(q)), and the joint-space mass matrix M(q) (kg m^2, kg).
  Eigen::VectorXd gravity_torques(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::sim
