#include "vantage/sim/arm_plant.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_files.hpp"

namespace vantage::sim {
namespace {

using robot::ChainJoint;
using robot::JointType;
using robot::SerialChain;

constexpr double kPi = std::numbers::pi;

Isometry3 translation(const Vec3& t) {
  Isometry3 T = Isometry3::Identity();
  T.translation() = t;
  return T;
}

Isometry3 rotation(double angle_rad, const Vec3& axis) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  return T;
}

// Standard DH fixed part of link i: Tz(d) Tx(a) Rx(alpha).
Isometry3 dh_fixed(double a, double d, double alpha) {
  return translation(Vec3(0, 0, d)) * translation(Vec3(a, 0, 0)) * rotation(alpha, Vec3::UnitX());
}

// The Barrett WAM from its public DH parameters. Link frame L_i = DH frame i-1 turned by q_i
// about its z, so T_L(i-1)_Li = dh_fixed(i-1) * Rz(q_i); the camera sits 5 cm beyond the flange
// looking along the flange's z.
SerialChain make_wam() {
  const double a[7] = {0, 0, 0.045, -0.045, 0, 0, 0};
  const double d[7] = {0, 0, 0.55, 0, 0.3, 0, 0.0609};
  const double alpha[7] = {-kPi / 2, kPi / 2, -kPi / 2, kPi / 2, -kPi / 2, kPi / 2, 0};
  const double mass[7] = {8.4, 4.8, 1.7, 2.1, 1.1, 0.5, 1.4};
  const double gyration[7] = {0.10, 0.08, 0.06, 0.06, 0.04, 0.03, 0.04};  // m
  const double damping[7] = {1.0, 1.0, 0.5, 0.5, 0.1, 0.1, 0.05};
  const double effort[7] = {60, 60, 45, 30, 10, 10, 5};
  SerialChain c;
  c.robot_name = "wam7_dh";
  c.base_link = "base";
  c.camera_link = "camera";
  c.base_inertial.mass_kg = 10.0;
  for (int i = 0; i < 7; ++i) {
    ChainJoint j;
    j.name = "j" + std::to_string(i + 1);
    j.child_link = "link" + std::to_string(i + 1);
    j.T_parent_joint = i == 0 ? Isometry3::Identity() : dh_fixed(a[i - 1], d[i - 1], alpha[i - 1]);
    j.axis_J = Vec3::UnitZ();
    j.lower = -2.6;
    j.upper = 2.6;
    j.velocity_limit = 2.0;
    j.effort_limit = effort[i];
    j.damping = damping[i];
    j.inertial.mass_kg = mass[i];
    j.inertial.com_L =
        0.5 * dh_fixed(a[i], d[i], alpha[i]).translation() + Vec3(0.01, -0.005, 0.015);
    const double r2 = gyration[i] * gyration[i];
    Mat3 I = mass[i] * r2 * Vec3(1.0, 1.1, 0.8).asDiagonal();
    I(0, 1) = I(1, 0) = 0.05 * mass[i] * r2;
    j.inertial.inertia_com_L = I;
    c.joints.push_back(j);
  }
  c.T_last_camera = dh_fixed(a[6], d[6], alpha[6]) * translation(Vec3(0, 0, 0.05)) *
                    rotation(-kPi / 2, Vec3::UnitY());
  return c;
}

// Planar 2-link arm in the world x-z plane: both axes along y, link lengths l1 (joint 0 to 1),
// COMs r1, r2 along each link's x (with an offset along y that gravity torques do not see).
struct TwoLink {
  double l1 = 0.5, r1 = 0.2, r2 = 0.15, m1 = 3.0, m2 = 1.5, I1 = 0.02, I2 = 0.008;  // I about y
};

SerialChain make_two_link(const TwoLink& p) {
  SerialChain c;
  c.robot_name = "two_link";
  for (int i = 0; i < 2; ++i) {
    ChainJoint j;
    j.name = "j" + std::to_string(i + 1);
    j.T_parent_joint = i == 0 ? Isometry3::Identity() : translation(Vec3(p.l1, 0, 0));
    j.axis_J = Vec3::UnitY();
    j.lower = -3;
    j.upper = 3;
    j.effort_limit = 100;
    j.damping = 0.2;
    j.inertial.mass_kg = i == 0 ? p.m1 : p.m2;
    j.inertial.com_L = Vec3(i == 0 ? p.r1 : p.r2, 0.03, 0.0);
    Mat3 I = Mat3::Zero();
    I(0, 0) = I(2, 2) = 0.01;
    I(1, 1) = i == 0 ? p.I1 : p.I2;
    I(0, 2) = I(2, 0) = 0.002;  // a product of inertia that the y moments do not see
    j.inertial.inertia_com_L = I;
    c.joints.push_back(j);
  }
  c.T_last_camera = translation(Vec3(0.3, 0, 0));
  return c;
}

// Independent forward kinematics of a SerialChain: T_W_base * prod(T_parent_joint * motion(q)).
std::vector<Isometry3> reference_fk(const SerialChain& c, const Isometry3& T_W_base,
                                    const Eigen::VectorXd& q) {
  std::vector<Isometry3> T{T_W_base};
  for (int i = 0; i < c.dof(); ++i) {
    const ChainJoint& j = c.joints[static_cast<std::size_t>(i)];
    const Isometry3 motion = j.type == JointType::kPrismatic
                                 ? translation(q[i] * j.axis_J.normalized())
                                 : rotation(q[i], j.axis_J);
    T.push_back(T.back() * j.T_parent_joint * motion);
  }
  T.push_back(T.back() * c.T_last_camera);  // camera last
  return T;
}

double pose_error(const Isometry3& a, const Isometry3& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

Eigen::VectorXd wam_pose() {
  Eigen::VectorXd q(7);
  q << 0.3, 0.8, -0.2, 1.4, 0.3, -0.6, 0.5;
  return q;
}

Isometry3 wam_base() {
  return make_pose(Vec3(0.2, -0.1, 0.4), Vec3(0.0, 0.0, 0.7));
}

TEST(ArmPlant, HoldsAPoseAgainstGravity) {
  ArmPlant plant(make_wam(), wam_base());
  const Eigen::VectorXd q0 = wam_pose();
  // The pose loads the shoulder: holding it is a real test of gravity compensation.
  EXPECT_GT(std::abs(plant.gravity_torques(q0)[1]), 10.0);
  plant.reset(q0);
  const Isometry3 T0 = plant.camera_body_pose();
  EXPECT_LT(pose_error(T0, plant.camera_body_pose_at(q0)), 1e-12);
  for (int k = 0; k < 20; ++k) plant.advance(q0, q0, 0.1);
  EXPECT_NEAR(plant.time_s(), 2.0, 1e-12);
  const Isometry3 T1 = plant.camera_body_pose();
  EXPECT_LT((T1.translation() - T0.translation()).norm(), 1e-3);
  EXPECT_LT(rotation_angle_rad(Mat3(T1.linear()), Mat3(T0.linear())), 1e-3);
  EXPECT_LT(plant.velocities().cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(plant.stats().saturated_steps, 0);
  EXPECT_EQ(plant.stats().control_steps, 2000);
  EXPECT_LT(plant.stats().max_effort_ratio, 1.0);
}

TEST(ArmPlant, ZeroGainsStillCompensateGravityExactly) {
  // kp = kd = 0: the controller is pure gravity + damping compensation; at rest the arm stays.
  ArmPlantConfig cfg;
  cfg.kp_per_s2 = 0.0;
  cfg.kd_per_s = 0.0;
  ArmPlant plant(make_wam(), wam_base(), cfg);
  const Eigen::VectorXd q0 = wam_pose();
  plant.reset(q0);
  plant.advance(q0, q0, 1.0);
  EXPECT_LT((plant.positions() - q0).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((plant.torques() - plant.gravity_torques(q0)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ArmPlant, TracksASlowTrajectoryWithinAMillimetre) {
  ArmPlant plant(make_wam(), wam_base());
  const Eigen::VectorXd q0 = wam_pose();
  const Eigen::VectorXd q1 = q0 + Eigen::VectorXd::Constant(7, 0.2);
  plant.reset(q0);
  const int segments = 20;  // 0.1 s each: a mapping period
  double max_err_m = 0.0, max_err_rad = 0.0;
  for (int k = 0; k < segments; ++k) {
    const Eigen::VectorXd a = q0 + (q1 - q0) * (static_cast<double>(k) / segments);
    const Eigen::VectorXd b = q0 + (q1 - q0) * (static_cast<double>(k + 1) / segments);
    plant.advance(a, b, 0.1);
    const Isometry3 T_ref = plant.camera_body_pose_at(b);
    const Isometry3 T = plant.camera_body_pose();
    const double e_m = (T.translation() - T_ref.translation()).norm();
    const double e_rad = rotation_angle_rad(Mat3(T.linear()), Mat3(T_ref.linear()));
    EXPECT_LE(e_m, 1e-3) << "segment " << k;
    max_err_m = std::max(max_err_m, e_m);
    max_err_rad = std::max(max_err_rad, e_rad);
  }
  EXPECT_LT(max_err_rad, 2e-3);
  EXPECT_EQ(plant.stats().saturated_steps, 0);
  EXPECT_LT(plant.stats().max_effort_ratio, 1.0);
  std::printf(
      "slow track: camera error max %.3g m, %.3g rad at 0.1 s checkpoints; joint error "
      "max %.3g rad over all control samples; effort ratio max %.3f\n",
      max_err_m, max_err_rad, plant.stats().max_tracking_error, plant.stats().max_effort_ratio);
}

TEST(ArmPlant, TorquesStayWithinEffortLimitsOnAnAggressiveMove) {
  const SerialChain chain = make_wam();
  ArmPlant plant(chain, wam_base());
  const Eigen::VectorXd q0 = wam_pose();
  Eigen::VectorXd q1 = q0;
  q1 << -0.6, -0.4, 0.7, 0.2, -0.9, 0.8, -0.7;  // about 1.2 rad per joint in 0.25 s
  plant.reset(q0);
  const int segments = 50;
  const double dt = 0.005;
  for (int k = 0; k < segments; ++k) {
    const Eigen::VectorXd a = q0 + (q1 - q0) * (static_cast<double>(k) / segments);
    const Eigen::VectorXd b = q0 + (q1 - q0) * (static_cast<double>(k + 1) / segments);
    plant.advance(a, b, dt);
    for (int i = 0; i < 7; ++i) {
      EXPECT_LE(std::abs(plant.torques()[i]), chain.joints[i].effort_limit * (1 + 1e-12))
          << "joint " << i << " at segment " << k;
    }
  }
  EXPECT_GT(plant.stats().saturated_steps, 0);
  EXPECT_GT(plant.stats().max_effort_ratio, 1.0);
  // Once the reference stops, the arm settles on it.
  for (int k = 0; k < 20; ++k) plant.advance(q1, q1, 0.1);
  EXPECT_LT((plant.positions() - q1).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(
      (plant.camera_body_pose().translation() - plant.camera_body_pose_at(q1).translation()).norm(),
      1e-4);
}

TEST(ArmPlant, TwoLinkGravityTorqueAndMassMatrixMatchTheAnalyticValues) {
  const TwoLink p;
  const double g = 9.81;
  ArmPlant plant(make_two_link(p), Isometry3::Identity());
  for (const auto& [q1, q2] : {std::pair{0.0, 0.0}, {0.4, -0.9}, {-1.2, 2.0}, {2.5, 0.3}}) {
    Eigen::VectorXd q(2);
    q << q1, q2;
    // Angles below horizontal (x turns about +y towards -z): G = -dV/dq.
    const double G1 = p.m1 * g * p.r1 * std::cos(q1) +
                      p.m2 * g * (p.l1 * std::cos(q1) + p.r2 * std::cos(q1 + q2));
    const double G2 = p.m2 * g * p.r2 * std::cos(q1 + q2);
    const Eigen::VectorXd tau = plant.gravity_torques(q);
    EXPECT_NEAR(tau[0], -G1, 1e-9);
    EXPECT_NEAR(tau[1], -G2, 1e-9);

    const double c2 = std::cos(q2);
    const double M11 = p.I1 + p.I2 + p.m1 * p.r1 * p.r1 +
                       p.m2 * (p.l1 * p.l1 + p.r2 * p.r2 + 2 * p.l1 * p.r2 * c2);
    const double M12 = p.I2 + p.m2 * (p.r2 * p.r2 + p.l1 * p.r2 * c2);
    const double M22 = p.I2 + p.m2 * p.r2 * p.r2;
    const Eigen::MatrixXd M = plant.mass_matrix(q);
    EXPECT_NEAR(M(0, 0), M11, 1e-12);
    EXPECT_NEAR(M(0, 1), M12, 1e-12);
    EXPECT_NEAR(M(1, 0), M12, 1e-12);
    EXPECT_NEAR(M(1, 1), M22, 1e-12);

    // And the controller applies exactly that at rest on the reference.
    plant.reset(q);
    plant.advance(q, q, 0.01);
    EXPECT_NEAR(plant.torques()[0], -G1, 1e-6);
    EXPECT_NEAR(plant.torques()[1], -G2, 1e-6);
  }
}

TEST(ArmPlant, UnactuatedPendulumSwingsWithTheAnalyticPeriod) {
  // One link, no damping, effort limit ~0 so the controller cannot act: a compound pendulum
  // with period 2 pi sqrt((I_c + m r^2) / (m g r)) (small amplitude).
  const double m = 2.0, r = 0.3, Ic = 0.01, g = 9.81;
  SerialChain c;
  ChainJoint j;
  j.name = "j1";
  j.axis_J = Vec3::UnitY();
  j.effort_limit = 1e-300;
  j.inertial.mass_kg = m;
  j.inertial.com_L = Vec3(r, 0, 0);
  j.inertial.inertia_com_L = Vec3(0.01, Ic, 0.01).asDiagonal();
  c.joints.push_back(j);
  ArmPlant plant(c, Isometry3::Identity());
  const double down = kPi / 2, amplitude = 0.05;
  Eigen::VectorXd q(1);
  q << down + amplitude;
  plant.reset(q);
  const double T0 = 2 * kPi * std::sqrt((Ic + m * r * r) / (m * g * r));
  const double expected = T0 * (1 + amplitude * amplitude / 16);
  // Upward zero crossings of q - down, linearly interpolated.
  std::vector<double> crossings;
  double prev = amplitude;
  const double dt = 1e-3;
  while (crossings.size() < 3 && plant.time_s() < 10) {
    plant.advance(plant.positions(), plant.positions(), dt);
    const double x = plant.positions()[0] - down;
    if (prev < 0 && x >= 0) crossings.push_back(plant.time_s() - dt * x / (x - prev));
    prev = x;
  }
  ASSERT_EQ(crossings.size(), 3u);
  const double period = (crossings.back() - crossings.front()) / 2;
  EXPECT_NEAR(period, expected, 1e-4 * expected);
}

TEST(ArmPlant, CameraPoseAtMatchesAnIndependentForwardKinematics) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  // The WAM, and a chain with skew axes and a prismatic joint.
  SerialChain skew;
  skew.robot_name = "skew";
  const Vec3 axes[3] = {Vec3(1, 2, 3), Vec3(0, 1, -1), Vec3(-1, 0, 0.5)};
  for (int i = 0; i < 3; ++i) {
    ChainJoint j;
    j.name = "s" + std::to_string(i);
    j.type = i == 1 ? JointType::kPrismatic : JointType::kRevolute;
    j.T_parent_joint = make_pose(Vec3(0.1 * i, 0.2, 0.3), Vec3(0.3, -0.2 * i, 0.5));
    j.axis_J = axes[i].normalized();
    j.inertial.mass_kg = 1.0;
    j.inertial.com_L = Vec3(0.05, 0.02, -0.01);
    j.inertial.inertia_com_L = Vec3(0.01, 0.012, 0.009).asDiagonal();
    skew.joints.push_back(j);
  }
  skew.T_last_camera = make_pose(Vec3(0.1, 0, 0.02), Vec3(0.1, 0.2, 0.3));

  for (const SerialChain& chain : {make_wam(), skew}) {
    const Isometry3 T_W_base = make_pose(Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), 0.4, u(rng)));
    ArmPlant plant(chain, T_W_base);
    std::vector<Isometry3> T_W_L;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(chain.dof());
      for (int i = 0; i < chain.dof(); ++i) q[i] = u(rng);
      const std::vector<Isometry3> ref = reference_fk(chain, T_W_base, q);
      EXPECT_LT(pose_error(plant.camera_body_pose_at(q), ref.back()), 1e-9) << chain.robot_name;
      plant.reset(q);
      EXPECT_LT(pose_error(plant.camera_body_pose(), ref.back()), 1e-9);
      plant.link_poses(T_W_L);
      ASSERT_EQ(T_W_L.size(), static_cast<std::size_t>(chain.dof()) + 1);
      for (std::size_t i = 0; i < T_W_L.size(); ++i) {
        EXPECT_LT(pose_error(T_W_L[i], ref[i]), 1e-9) << chain.robot_name << " link " << i;
      }
    }
  }
}

TEST(ArmPlant, RejectsBadConfigurationAndInput) {
  const SerialChain wam = make_wam();
  const auto throws_one_line = [&](const ArmPlantConfig& cfg, const SerialChain& chain,
                                   const Isometry3& T) {
    try {
      ArmPlant plant(chain, T, cfg);
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  const Isometry3 I = Isometry3::Identity();
  ArmPlantConfig cfg;
  EXPECT_FALSE(throws_one_line(cfg, wam, I));
  cfg.step_s = 0;
  EXPECT_TRUE(throws_one_line(cfg, wam, I));
  cfg = {};
  cfg.step_s = 2e-3;  // > control period
  EXPECT_TRUE(throws_one_line(cfg, wam, I));
  cfg = {};
  cfg.control_period_s = std::nan("");
  EXPECT_TRUE(throws_one_line(cfg, wam, I));
  cfg = {};
  cfg.kp_per_s2 = -1;
  EXPECT_TRUE(throws_one_line(cfg, wam, I));
  cfg = {};
  cfg.kd_per_s = 1000;  // kd T = 1: the sampled loop would ring
  EXPECT_TRUE(throws_one_line(cfg, wam, I));
  cfg = {};
  cfg.gravity_mps2 = 0.0;  // allowed: no gravity
  EXPECT_FALSE(throws_one_line(cfg, wam, I));
  cfg.gravity_mps2 = -9.81;
  EXPECT_TRUE(throws_one_line(cfg, wam, I));
  cfg = {};
  Isometry3 scaled = I;
  scaled.linear() *= 2.0;
  EXPECT_TRUE(throws_one_line(cfg, wam, scaled));
  EXPECT_TRUE(throws_one_line(cfg, SerialChain{}, I));
  SerialChain bad = wam;
  bad.joints[3].inertial.mass_kg = -1;
  EXPECT_TRUE(throws_one_line(cfg, bad, I));
  bad = wam;
  bad.joints[2].axis_J = Vec3::Zero();
  EXPECT_TRUE(throws_one_line(cfg, bad, I));
  bad = wam;
  bad.joints[5].inertial.inertia_com_L = Vec3(1.0, 0.1, 0.1).asDiagonal();  // 0.1+0.1 < 1
  EXPECT_TRUE(throws_one_line(cfg, bad, I));
  bad = wam;
  bad.joints.back().inertial = robot::Inertial{};  // a massless tip turning about its axis
  EXPECT_TRUE(throws_one_line(cfg, bad, I));

  ArmPlant plant(wam, I);
  EXPECT_THROW(plant.reset(Eigen::VectorXd::Zero(6)), std::invalid_argument);
  EXPECT_THROW(plant.reset(Eigen::VectorXd::Constant(7, std::nan(""))), std::invalid_argument);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  EXPECT_THROW(plant.advance(q, Eigen::VectorXd::Zero(8), 0.1), std::invalid_argument);
  EXPECT_THROW(plant.advance(q, q, -0.1), std::invalid_argument);
  EXPECT_THROW(plant.camera_body_pose_at(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  plant.advance(q, q, 0.0);  // nothing happens
  EXPECT_EQ(plant.time_s(), 0.0);
}

TEST(ArmPlant, ShortensTheStepForAHeavilyDampedLightLink) {
  // A light tip (about 3e-5 kg m^2 about its axis) with damping 0.3 N m s/rad decays at about
  // 1e4 /s: a 0.5 ms RK4 step would blow up (h * rate = 5 > 2.78).
  TwoLink p;
  SerialChain c = make_two_link(p);
  c.joints[1].damping = 0.3;
  c.joints[1].inertial.mass_kg = 0.1;
  c.joints[1].inertial.com_L = Vec3(0.01, 0, 0);
  c.joints[1].inertial.inertia_com_L = Vec3(2e-5, 2e-5, 2e-5).asDiagonal();
  ArmPlant plant(c, Isometry3::Identity());
  EXPECT_LT(plant.integrator_step_bound_s(), 1e-4);
  EXPECT_GT(plant.integrator_step_bound_s(), 1e-5);
  Eigen::VectorXd q(2), q1(2);
  q << 0.3, -0.4;
  q1 << 0.35, -0.3;
  plant.reset(q);
  plant.advance(q, q1, 0.1);
  ASSERT_TRUE(plant.positions().allFinite());
  // Stable, but slower to settle: within a 1 ms control period such damping relaxes the tip's
  // velocity long before the next sample, so the sampled compensation acts with about a tenth
  // of its gain on that joint (settling time constant ~0.25 s instead of 25 ms).
  plant.advance(q1, q1, 1.0);
  ASSERT_TRUE(plant.positions().allFinite());
  EXPECT_LT((plant.positions() - q1).cwiseAbs().maxCoeff(), 5e-3);
  EXPECT_LT(plant.velocities().cwiseAbs().maxCoeff(), 0.05);
}

TEST(ArmPlant, ShippedWamUrdfHoldsAndTracks) {
  const std::filesystem::path file = testing::source_dir() / "config" / "robots" / "wam7.urdf";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is missing";
  const SerialChain chain = robot::load_urdf_chain(file, "camera");
  ASSERT_EQ(chain.dof(), 7);
  const Isometry3 T_W_base = make_pose(Vec3(0.0, 0.0, 0.8), Vec3(0.0, 0.0, 0.3));
  ArmPlant plant(chain, T_W_base);
  const Eigen::VectorXd q0 = wam_pose();
  EXPECT_LT(pose_error(plant.camera_body_pose_at(q0), reference_fk(chain, T_W_base, q0).back()),
            1e-9);
  plant.reset(q0);
  const Isometry3 T0 = plant.camera_body_pose();
  for (int k = 0; k < 20; ++k) plant.advance(q0, q0, 0.1);
  EXPECT_LT((plant.camera_body_pose().translation() - T0.translation()).norm(), 1e-3);
  const Eigen::VectorXd q1 = q0 + Eigen::VectorXd::Constant(7, 0.2);
  double max_err_m = 0.0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd a = q0 + (q1 - q0) * (k / 20.0);
    const Eigen::VectorXd b = q0 + (q1 - q0) * ((k + 1) / 20.0);
    plant.advance(a, b, 0.1);
    const double e_m =
        (plant.camera_body_pose().translation() - plant.camera_body_pose_at(b).translation())
            .norm();
    EXPECT_LE(e_m, 1e-3) << "segment " << k;
    max_err_m = std::max(max_err_m, e_m);
  }
  EXPECT_EQ(plant.stats().saturated_steps, 0);
  EXPECT_LT(plant.stats().max_effort_ratio, 1.0);
  std::printf(
      "wam7.urdf slow track: camera error max %.3g m; joint error max %.3g rad; effort "
      "ratio max %.3f; step bound %.3g ms\n",
      max_err_m, plant.stats().max_tracking_error, plant.stats().max_effort_ratio,
      plant.integrator_step_bound_s() * 1e3);
}

TEST(ArmPlant, SimulatesASecondInWellUnderASecond) {
  for (const double step_s : {0.5e-3, 0.25e-3, 1e-3}) {
    ArmPlantConfig cfg;
    cfg.step_s = step_s;
    ArmPlant plant(make_wam(), wam_base(), cfg);
    const Eigen::VectorXd q0 = wam_pose();
    const Eigen::VectorXd q1 = q0 + Eigen::VectorXd::Constant(7, 0.3);
    plant.reset(q0);
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < 10; ++k) {
      plant.advance(q0 + (q1 - q0) * (k / 10.0), q0 + (q1 - q0) * ((k + 1) / 10.0), 0.1);
    }
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("WAM plant: %.3f s wall per simulated second (RK4 step %.3g ms, control %.3g ms)\n",
                wall_s, plant.integrator_step_bound_s() * 1e3,
                plant.config().control_period_s * 1e3);
    if (step_s == cfg.step_s && step_s == ArmPlantConfig{}.step_s) {
      EXPECT_LT(wall_s, 1.0);  // loose: a shared 2-core machine; the report quotes the number
    }
  }
}

}  // namespace
}  // namespace vantage::sim
