// ArmPlant: the Simbody model of a SerialChain and its computed-torque controller.
//
// This translation unit includes Simbody: it is compiled with -UNDEBUG (Debian's Simbody was
// built without NDEBUG and its class layouts depend on it) and never opens namespace SimTK at
// file scope (its unconstrained operator!= breaks Eigen).
#include "vantage/sim/arm_plant.hpp"

#include <simbody/internal/Force_Custom.h>
#include <simbody/internal/Force_Gravity.h>
#include <simbody/internal/Force_MobilityLinearDamper.h>
#include <simbody/internal/GeneralForceSubsystem.h>
#include <simbody/internal/MobilizedBody_Ground.h>
#include <simbody/internal/MobilizedBody_Pin.h>
#include <simbody/internal/MobilizedBody_Slider.h>
#include <simbody/internal/MultibodySystem.h>
#include <simbody/internal/SimbodyMatterSubsystem.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace vantage::sim {
namespace {

SimTK::Transform to_simtk(const Isometry3& T) {
  SimTK::Mat33 R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R(i, j) = T.linear()(i, j);
  }
  const Vec3 p = T.translation();
  // Trusted: every pose passed here was checked orthonormal (is_valid_pose) or built so.
  return SimTK::Transform(SimTK::Rotation(R, true), SimTK::Vec3(p.x(), p.y(), p.z()));
}

Isometry3 from_simtk(const SimTK::Transform& X) {
  Isometry3 T = Isometry3::Identity();
  const SimTK::Mat33& R = X.R().asMat33();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) T.linear()(i, j) = R(i, j);
  }
  T.translation() = Vec3(X.p()[0], X.p()[1], X.p()[2]);
  return T;
}

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("ArmPlant: " + what);
}

bool finite(double v) {
  return std::isfinite(v);
}

void check_config(const ArmPlantConfig& c) {
  if (!finite(c.step_s) || c.step_s <= 0.0) fail("step_s must be finite and > 0");
  if (!finite(c.control_period_s) || c.control_period_s <= 0.0) {
    fail("control_period_s must be finite and > 0");
  }
  if (c.step_s > c.control_period_s * (1.0 + 1e-12)) fail("step_s must be <= control_period_s");
  if (!finite(c.kp_per_s2) || c.kp_per_s2 < 0.0) fail("kp_per_s2 must be finite and >= 0");
  if (!finite(c.kd_per_s) || c.kd_per_s < 0.0) fail("kd_per_s must be finite and >= 0");
  if (c.kd_per_s * c.control_period_s > 0.5) {
    fail("kd_per_s * control_period_s must be <= 0.5 (sampled loop stability)");
  }
  if (c.kp_per_s2 * c.control_period_s * c.control_period_s > 0.1) {
    fail("kp_per_s2 * control_period_s^2 must be <= 0.1 (sampled loop stability)");
  }
  if (!finite(c.gravity_mps2) || c.gravity_mps2 < 0.0) fail("gravity_mps2 must be finite and >= 0");
}

void check_inertial(const robot::Inertial& in, const std::string& where) {
  if (!finite(in.mass_kg) || in.mass_kg < 0.0) fail(where + ": mass must be finite and >= 0");
  if (!in.com_L.allFinite()) fail(where + ": centre of mass is not finite");
  const Mat3& I = in.inertia_com_L;
  if (!I.allFinite()) fail(where + ": inertia is not finite");
  const double scale = std::max(1e-12, I.cwiseAbs().maxCoeff());
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    fail(where + ": inertia is not symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (I + I.transpose()));
  const Vec3 m = eig.eigenvalues();  // ascending
  const double tol = 1e-9 * scale;
  if (m[0] < -tol) fail(where + ": inertia is not positive semi-definite");
  if (m[0] + m[1] < m[2] - tol) fail(where + ": principal moments violate the triangle inequality");
}

// Rotation whose z column is the unit vector `axis` (a Pin turns about its frames' z, a Slider
// moves along their x: for a Slider the x column is the axis).
Mat3 frame_with_axis(const Vec3& axis, bool along_x) {
  const Mat3 R_z = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix();
  if (!along_x) return R_z;
  // Columns (axis, ., .): rotate the z-aligned frame so that its x column is the axis.
  Mat3 R;
  R.col(0) = R_z.col(2);
  R.col(1) = R_z.col(0);
  R.col(2) = R_z.col(1);
  return R;
}

// Adds the controller's torques (held constant over a control period) as mobility forces. They
// live outside the State, so Simbody cannot see them change: every evaluation sets Q and U
// first (set_state), which invalidates the cached forces.
class HeldTorques : public SimTK::Force::Custom::Implementation {
 public:
  HeldTorques(const std::vector<SimTK::MobilizedBody>* bodies, const Eigen::VectorXd* tau)
      : bodies_(bodies), tau_(tau) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& /*bodyForces*/,
                 SimTK::Vector_<SimTK::Vec3>& /*particleForces*/,
                 SimTK::Vector& mobilityForces) const override {
    for (std::size_t i = 0; i < bodies_->size(); ++i) {
      (*bodies_)[i].applyOneMobilityForce(state, 0, (*tau_)[static_cast<Eigen::Index>(i)],
                                          mobilityForces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& /*state*/) const override { return 0.0; }

 private:
  const std::vector<SimTK::MobilizedBody>* bodies_;
  const Eigen::VectorXd* tau_;
};

}  // namespace

struct ArmPlant::Impl {
  ArmPlantConfig config;
  double step_s = 0.0;  // integrator step bound actually used (config.step_s or less), s
  int n = 0;
  Isometry3 T_W_base = Isometry3::Identity();
  Isometry3 T_last_camera = Isometry3::Identity();
  Eigen::VectorXd damping;         // N m s/rad or N s/m
  Eigen::VectorXd effort;          // N m or N; 0: unlimited
  Eigen::VectorXd velocity_limit;  // rad/s or m/s; 0: unlimited

  // The Simbody system (never moves: Impl lives behind a unique_ptr).
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Force::Gravity gravity;
  std::vector<SimTK::MobilizedBody> bodies;  // joint i's link

  SimTK::State state;            // realized plant state (and the integrator's work state)
  mutable SimTK::State scratch;  // for camera_body_pose_at() and the diagnostics

  // Realized state and the held torques.
  Eigen::VectorXd q, u, tau;
  double time_s = 0.0;
  ArmPlantStats stats;

  // Integrator and controller work vectors (sized once).
  Eigen::VectorXd k_q[4], k_u[4], q_stage, u_stage, q_ref, qd_ref;
  SimTK::Vector applied_mobility, udot_cmd, bias, M_udot;

  void set_state(SimTK::State& s, const Eigen::VectorXd& qq, const Eigen::VectorXd& uu) const {
    SimTK::Vector& Q = s.updQ();
    for (int i = 0; i < n; ++i) Q[i] = qq[i];
    SimTK::Vector& U = s.updU();
    for (int i = 0; i < n; ++i) U[i] = uu[i];
  }

  // udot = f(q, u) under the held torques.
  void derivative(const Eigen::VectorXd& qq, const Eigen::VectorXd& uu, Eigen::VectorXd& udot) {
    set_state(state, qq, uu);
    system.realize(state, SimTK::Stage::Acceleration);
    const SimTK::Vector& ud = state.getUDot();
    for (int i = 0; i < n; ++i) udot[i] = ud[i];
  }

  // One classical Runge-Kutta 4 step of h seconds on (q, u); qdot = u for Pin and Slider.
  void rk4_step(double h) {
    k_q[0] = u;
    derivative(q, u, k_u[0]);
    q_stage = q + 0.5 * h * k_q[0];
    u_stage = u + 0.5 * h * k_u[0];
    k_q[1] = u_stage;
    derivative(q_stage, u_stage, k_u[1]);
    q_stage = q + 0.5 * h * k_q[1];
    u_stage = u + 0.5 * h * k_u[1];
    k_q[2] = u_stage;
    derivative(q_stage, u_stage, k_u[2]);
    q_stage = q + h * k_q[2];
    u_stage = u + h * k_u[2];
    k_q[3] = u_stage;
    derivative(q_stage, u_stage, k_u[3]);
    q += (h / 6.0) * (k_q[0] + 2.0 * k_q[1] + 2.0 * k_q[2] + k_q[3]);
    u += (h / 6.0) * (k_u[0] + 2.0 * k_u[1] + 2.0 * k_u[2] + k_u[3]);
  }

  // Computed torque at the current (q, u) for the reference (q_ref, qd_ref, qdd_ref = 0); sets
  // tau and updates the statistics. tau = bias + s * M qdd_cmd with bias = C - g + damping * u:
  // s = 1 unless a joint would exceed its effort limit, then the largest s in [0, 1] that keeps
  // every joint within its limit (the commanded acceleration keeps its direction in joint
  // space, so saturation slows the motion down instead of bending it); a joint whose bias alone
  // exceeds its limit is clamped.
  void control() {
    set_state(state, q, u);
    system.realize(state, SimTK::Stage::Velocity);
    // Position feedback as a catch-up velocity (kp / kd) e, scaled down as a whole where a joint
    // would exceed its velocity limit: after a large error the arm closes it at bounded speed
    // along a straight joint-space line. Unscaled, qdd_cmd = kp e + kd (qd_ref - qd).
    double err = 0.0, catch_up = 1.0;
    for (int i = 0; i < n; ++i) {
      const double e = q_ref[i] - q[i];
      err = std::max(err, std::abs(e));
      const double v =
          config.kd_per_s > 0.0 ? config.kp_per_s2 / config.kd_per_s * std::abs(e) : 0.0;
      if (velocity_limit[i] > 0.0 && v > velocity_limit[i]) {
        catch_up = std::min(catch_up, velocity_limit[i] / v);
      }
    }
    for (int i = 0; i < n; ++i) {
      const double e = q_ref[i] - q[i];
      udot_cmd[i] = catch_up * config.kp_per_s2 * e + config.kd_per_s * (qd_ref[i] - u[i]);
      applied_mobility[i] = -damping[i] * u[i];
    }
    // bias = M 0 + C - (applied): the generalized force that, added to gravity and damping,
    // produces no acceleration; M_udot = M udot_cmd.
    matter.calcResidualForceIgnoringConstraints(
        state, applied_mobility, gravity.getBodyForces(state), SimTK::Vector(), bias);
    matter.multiplyByM(state, udot_cmd, M_udot);
    double scale = 1.0;
    for (int i = 0; i < n; ++i) {
      const double limit = effort[i];
      if (limit <= 0.0) continue;
      const double b = bias[i], d = M_udot[i];
      stats.max_effort_ratio = std::max(stats.max_effort_ratio, std::abs(b + d) / limit);
      if (std::abs(b) >= limit) {
        continue;  // overloaded by gravity / Coriolis alone: clamped below, the others keep going
      } else if (b + d > limit) {
        scale = std::min(scale, (limit - b) / d);
      } else if (b + d < -limit) {
        scale = std::min(scale, (-limit - b) / d);
      }
    }
    bool saturated = scale < 1.0;
    for (int i = 0; i < n; ++i) {
      double t = bias[i] + scale * M_udot[i];
      if (effort[i] > 0.0 && std::abs(t) > effort[i]) {
        t = std::clamp(t, -effort[i], effort[i]);
        saturated = true;
      }
      tau[i] = t;
    }
    ++stats.control_steps;
    if (saturated) ++stats.saturated_steps;
    stats.max_tracking_error = std::max(stats.max_tracking_error, err);
  }

  void realize_current() {
    state.setTime(time_s);
    set_state(state, q, u);
    system.realize(state, SimTK::Stage::Velocity);
  }

  void check_q(const Eigen::VectorXd& v, const char* name) const {
    if (v.size() != n) {
      fail(std::string(name) + " has " + std::to_string(v.size()) + " entries, the arm has " +
           std::to_string(n) + " joints");
    }
    if (!v.allFinite()) fail(std::string(name) + " is not finite");
  }

  void pose_scratch(const Eigen::VectorXd& qq, SimTK::Stage stage) const {
    check_q(qq, "q");
    set_state(scratch, qq, Eigen::VectorXd::Zero(n));
    system.realize(scratch, stage);
  }
};

ArmPlant::ArmPlant(const robot::SerialChain& chain, const Isometry3& T_W_base,
                   const ArmPlantConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  check_config(config);
  m.config = config;
  const std::string src = chain.source.empty() ? chain.robot_name : chain.source;
  if (chain.joints.empty()) fail(src + ": the chain has no movable joints");
  if (!is_valid_pose(T_W_base)) fail("T_W_base is not a valid pose");
  if (!is_valid_pose(chain.T_last_camera)) fail(src + ": T_last_camera is not a valid pose");
  m.n = chain.dof();
  m.T_W_base = T_W_base;
  m.T_last_camera = chain.T_last_camera;
  m.damping.resize(m.n);
  m.effort.resize(m.n);
  m.velocity_limit.resize(m.n);

  m.gravity = SimTK::Force::Gravity(m.forces, m.matter, SimTK::UnitVec3(0.0, 0.0, -1.0),
                                    config.gravity_mps2);
  m.bodies.reserve(chain.joints.size());
  try {
    for (int i = 0; i < m.n; ++i) {
      const robot::ChainJoint& j = chain.joints[static_cast<std::size_t>(i)];
      const std::string where = src + ": joint " + j.name;
      if (!is_valid_pose(j.T_parent_joint)) fail(where + ": T_parent_joint is not a valid pose");
      if (!j.axis_J.allFinite() || j.axis_J.norm() < 1e-9) fail(where + ": zero axis");
      if (!finite(j.damping) || j.damping < 0.0) fail(where + ": damping must be >= 0");
      if (!finite(j.effort_limit) || j.effort_limit < 0.0) {
        fail(where + ": effort limit must be >= 0");
      }
      if (!finite(j.velocity_limit) || j.velocity_limit < 0.0) {
        fail(where + ": velocity limit must be >= 0");
      }
      check_inertial(j.inertial, where);
      m.damping[i] = j.damping;
      m.effort[i] = j.effort_limit;
      m.velocity_limit[i] = j.velocity_limit;

      // Mass properties about the body (= link) origin: parallel-axis shift of the central
      // inertia, I_o = I_c + m (|c|^2 1 - c c^T).
      const robot::Inertial& in = j.inertial;
      const Vec3& c = in.com_L;
      const Mat3 I_c = 0.5 * (in.inertia_com_L + in.inertia_com_L.transpose());
      const Mat3 I_o = I_c + in.mass_kg * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
      SimTK::Mat33 I_s;
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) I_s(r, k) = I_o(r, k);
      }
      const SimTK::Body::Rigid body(
          SimTK::MassProperties(in.mass_kg, SimTK::Vec3(c.x(), c.y(), c.z()), SimTK::Inertia(I_s)));

      // Mobilizer frames: F in the parent body at T_parent_joint with its z (Pin) or x (Slider)
      // along the axis; M in the child body with the same orientation relative to the joint
      // frame, so that at q = 0 the child link frame is the joint frame and
      // T_P_B(q) = T_parent_joint * motion(axis_J, q).
      const bool prismatic = j.type == robot::JointType::kPrismatic;
      Isometry3 T_J_M = Isometry3::Identity();
      T_J_M.linear() = frame_with_axis(j.axis_J.normalized(), prismatic);
      const Isometry3 T_P_J = i == 0 ? Isometry3(T_W_base * j.T_parent_joint) : j.T_parent_joint;
      SimTK::MobilizedBody& parent =
          i == 0 ? static_cast<SimTK::MobilizedBody&>(m.matter.updGround()) : m.bodies.back();
      const SimTK::Transform X_PF = to_simtk(T_P_J * T_J_M);
      const SimTK::Transform X_BM = to_simtk(T_J_M);
      if (prismatic) {
        m.bodies.push_back(SimTK::MobilizedBody::Slider(parent, X_PF, body, X_BM));
      } else {
        m.bodies.push_back(SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM));
      }
      if (j.damping > 0.0) {
        SimTK::Force::MobilityLinearDamper(m.forces, m.bodies.back(), SimTK::MobilizerUIndex(0),
                                           j.damping);
      }
    }
    SimTK::Force::Custom(m.forces, new HeldTorques(&m.bodies, &m.tau));
    m.state = m.system.realizeTopology();
    m.system.realizeModel(m.state);
  } catch (const SimTK::Exception::Base& e) {
    std::string what = e.getMessage();  // several lines: fold them into one
    std::replace(what.begin(), what.end(), '\n', ' ');
    fail(src + ": Simbody rejected the model: " + what);
  }
  if (m.state.getNQ() != m.n || m.state.getNU() != m.n) fail("unexpected Simbody state size");
  for (int i = 0; i < m.n; ++i) {
    if (m.bodies[static_cast<std::size_t>(i)].getFirstQIndex(m.state) != i ||
        m.bodies[static_cast<std::size_t>(i)].getFirstUIndex(m.state) != i) {
      fail("unexpected Simbody coordinate order");
    }
  }
  m.scratch = m.state;

  m.q = Eigen::VectorXd::Zero(m.n);
  m.u = Eigen::VectorXd::Zero(m.n);
  m.tau = Eigen::VectorXd::Zero(m.n);
  for (auto& k : m.k_q) k.resize(m.n);
  for (auto& k : m.k_u) k.resize(m.n);
  m.q_stage.resize(m.n);
  m.u_stage.resize(m.n);
  m.q_ref.resize(m.n);
  m.qd_ref.resize(m.n);
  m.applied_mobility.resize(m.n);
  m.udot_cmd.resize(m.n);
  m.bias.resize(m.n);
  m.M_udot.resize(m.n);

  // The joint-space inertia must be invertible (a massless tip link, or one with no inertia
  // about its axis, is not).
  const Eigen::MatrixXd M0 = mass_matrix(Eigen::VectorXd::Zero(m.n));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M0);
  const double lmax = eig.eigenvalues().maxCoeff();
  if (!(lmax > 0.0) || eig.eigenvalues().minCoeff() < 1e-10 * lmax) {
    fail(src + ": joint-space inertia is singular at q = 0 (a link without mass or inertia?)");
  }

  // The ODE's fastest mode is the joint damping against the joint-space inertia (the controller
  // acts between integrator steps, not inside them): the decay rates solve B v = lambda M v.
  // Keep h * lambda_max <= 0.5, well inside RK4's stability interval (-2.78, 0), at q = 0 and at
  // the middle of the joint ranges.
  m.step_s = config.step_s;
  Eigen::VectorXd q_mid(m.n);
  for (int i = 0; i < m.n; ++i) {
    const robot::ChainJoint& j = chain.joints[static_cast<std::size_t>(i)];
    q_mid[i] = finite(j.lower) && finite(j.upper) ? 0.5 * (j.lower + j.upper) : 0.0;
  }
  const Eigen::MatrixXd B = m.damping.asDiagonal();
  for (const Eigen::VectorXd& qs : {Eigen::VectorXd(Eigen::VectorXd::Zero(m.n)), q_mid}) {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(B, mass_matrix(qs));
    const double rate_per_s = modes.eigenvalues().maxCoeff();
    if (rate_per_s > 0.0) m.step_s = std::min(m.step_s, 0.5 / rate_per_s);
  }
  reset(m.q);
}

ArmPlant::~ArmPlant() = default;
ArmPlant::ArmPlant(ArmPlant&&) noexcept = default;
ArmPlant& ArmPlant::operator=(ArmPlant&&) noexcept = default;

int ArmPlant::dof() const {
  return impl_->n;
}
const ArmPlantConfig& ArmPlant::config() const {
  return impl_->config;
}
double ArmPlant::integrator_step_bound_s() const {
  return impl_->step_s;
}

void ArmPlant::reset(const Eigen::VectorXd& q) {
  Impl& m = *impl_;
  m.check_q(q, "q");
  m.q = q;
  m.u.setZero();
  m.tau.setZero();
  m.time_s = 0.0;
  m.stats = ArmPlantStats{};
  m.realize_current();
}

void ArmPlant::advance(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to,
                       double duration_s) {
  Impl& m = *impl_;
  m.check_q(q_from, "q_from");
  m.check_q(q_to, "q_to");
  if (!finite(duration_s) || duration_s < 0.0) fail("duration_s must be finite and >= 0");
  if (duration_s == 0.0) return;

  // Control periods and integrator steps that fill duration_s exactly.
  const auto periods =
      static_cast<long>(std::max(1.0, std::ceil(duration_s / m.config.control_period_s - 1e-9)));
  const double period = duration_s / static_cast<double>(periods);
  const auto steps = static_cast<long>(std::max(1.0, std::ceil(period / m.step_s - 1e-9)));
  const double h = period / static_cast<double>(steps);

  m.qd_ref = (q_to - q_from) / duration_s;
  for (long k = 0; k < periods; ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(periods);
    m.q_ref = q_from + s * (q_to - q_from);
    m.control();
    for (long j = 0; j < steps; ++j) m.rk4_step(h);
  }
  m.time_s += duration_s;
  if (!m.q.allFinite() || !m.u.allFinite()) {
    throw std::runtime_error("ArmPlant: the simulation diverged (non-finite state)");
  }
  m.stats.max_tracking_error =
      std::max(m.stats.max_tracking_error, (q_to - m.q).cwiseAbs().maxCoeff());
  m.realize_current();
}

const Eigen::VectorXd& ArmPlant::positions() const {
  return impl_->q;
}
const Eigen::VectorXd& ArmPlant::velocities() const {
  return impl_->u;
}
const Eigen::VectorXd& ArmPlant::torques() const {
  return impl_->tau;
}
double ArmPlant::time_s() const {
  return impl_->time_s;
}

Isometry3 ArmPlant::camera_body_pose() const {
  const Impl& m = *impl_;
  return from_simtk(m.bodies.back().getBodyTransform(m.state)) * m.T_last_camera;
}

Isometry3 ArmPlant::camera_body_pose_at(const Eigen::VectorXd& q) const {
  const Impl& m = *impl_;
  m.pose_scratch(q, SimTK::Stage::Position);
  return from_simtk(m.bodies.back().getBodyTransform(m.scratch)) * m.T_last_camera;
}

void ArmPlant::link_poses(std::vector<Isometry3>& T_W_L) const {
  const Impl& m = *impl_;
  T_W_L.resize(static_cast<std::size_t>(m.n) + 1);
  T_W_L[0] = m.T_W_base;
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    T_W_L[i + 1] = from_simtk(m.bodies[i].getBodyTransform(m.state));
  }
}

const ArmPlantStats& ArmPlant::stats() const {
  return impl_->stats;
}
void ArmPlant::reset_stats() {
  impl_->stats = ArmPlantStats{};
}

Eigen::VectorXd ArmPlant::gravity_torques(const Eigen::VectorXd& q) const {
  const Impl& m = *impl_;
  m.pose_scratch(q, SimTK::Stage::Velocity);
  // At rest and without acceleration the residual is -(generalized gravity).
  SimTK::Vector residual;
  m.matter.calcResidualForceIgnoringConstraints(
      m.scratch, SimTK::Vector(), m.gravity.getBodyForces(m.scratch), SimTK::Vector(), residual);
  Eigen::VectorXd tau(m.n);
  for (int i = 0; i < m.n; ++i) tau[i] = residual[i];
  return tau;
}

Eigen::MatrixXd ArmPlant::mass_matrix(const Eigen::VectorXd& q) const {
  const Impl& m = *impl_;
  m.pose_scratch(q, SimTK::Stage::Position);
  SimTK::Matrix M;
  m.matter.calcM(m.scratch, M);
  Eigen::MatrixXd out(m.n, m.n);
  for (int r = 0; r < m.n; ++r) {
    for (int c = 0; c < m.n; ++c) out(r, c) = M(r, c);
  }
  return out;
}

}  // namespace vantage::sim
