// SerialArm on the shipped WAM and the arm6 fixture: FK against Barrett's standard DH product and
// KDL (the reference: FK of the camera pose and the Jacobian to 1e-9), IK round trips with the
// roll free, limits, self-collision, the motion_check_steps bound, path length and parameter_at.
#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "sanitizers.hpp"
#include "vantage/robot/serial_arm.hpp"

// A malloc-counting guard: this executable's malloc (ELF interposition over glibc's, which it
// calls) counts the calls made while counting is on. Eigen allocates through malloc directly, so
// operator new alone would not see it. Not under the sanitizers, which interpose malloc too.
#if VANTAGE_SANITIZED
#define VANTAGE_COUNT_MALLOC 0
#else
#define VANTAGE_COUNT_MALLOC 1
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_mallocs{0};
}  // namespace
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_realloc(p, n);
}
}
#endif

namespace vantage::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(VANTAGE_SOURCE_DIR) / relative;
}

// A base pose off the identity, so the world frame matters in every check.
Isometry3 test_base_pose() {
  return make_pose(Vec3(0.3, -0.2, 0.75), Vec3(0.1, -0.05, 0.6));
}

std::shared_ptr<const SerialArm> wam(Isometry3 T_W_base = Isometry3::Identity()) {
  SerialArmConfig config;
  config.T_W_base = T_W_base;
  return SerialArm::from_urdf(source_path("config/robots/wam7.urdf"), "camera", config);
}

std::shared_ptr<const SerialArm> arm6(Isometry3 T_W_base = Isometry3::Identity()) {
  SerialArmConfig config;
  config.T_W_base = T_W_base;
  return SerialArm::from_urdf(source_path("tests/robot/data/arm6.urdf"), "camera", config);
}

// ---- The references

Isometry3 dh(double theta, double d, double a, double alpha) {
  Isometry3 T = Isometry3::Identity();
  T.rotate(Eigen::AngleAxisd(theta, Vec3::UnitZ()));
  T.translate(Vec3(0, 0, d));
  T.translate(Vec3(a, 0, 0));
  T.rotate(Eigen::AngleAxisd(alpha, Vec3::UnitX()));
  return T;
}

// Barrett's standard DH product: the WAM base frame to the wrist (tool flange) frame 7.
Isometry3 wam_dh_wrist(const Configuration& q) {
  const double a[] = {0, 0, 0.045, -0.045, 0, 0, 0};
  const double d[] = {0, 0, 0.55, 0, 0.3, 0, 0.0609};
  const double alpha[] = {-kPi / 2, kPi / 2, -kPi / 2, kPi / 2, -kPi / 2, kPi / 2, 0};
  Isometry3 T = Isometry3::Identity();
  for (int i = 0; i < 7; ++i) T = T * dh(q[i], d[i], a[i], alpha[i]);
  return T;
}

KDL::Frame to_kdl(const Isometry3& T) {
  const Mat3& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

Isometry3 from_kdl(const KDL::Frame& F) {
  Isometry3 T = Isometry3::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(r, c);
    T.translation()[r] = F.p[r];
  }
  return T;
}

// The KDL chain world -> camera, built by hand from the SerialChain: a fixed segment for the
// base pose, one segment per movable joint (its joint on the axis through the joint origin,
// expressed in the parent frame; tip = the joint origin), a fixed segment for the camera.
KDL::Chain kdl_chain(const SerialArm& arm) {
  KDL::Chain chain;
  chain.addSegment(
      KDL::Segment("world_to_base", KDL::Joint(KDL::Joint::None), to_kdl(arm.config().T_W_base)));
  for (const ChainJoint& j : arm.chain().joints) {
    const KDL::Frame F = to_kdl(j.T_parent_joint);
    const KDL::Vector axis = F.M * KDL::Vector(j.axis_J.x(), j.axis_J.y(), j.axis_J.z());
    const KDL::Joint joint(
        j.name, F.p, axis,
        j.type == JointType::kRevolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis);
    chain.addSegment(KDL::Segment(j.child_link, joint, F));
  }
  chain.addSegment(
      KDL::Segment("camera", KDL::Joint(KDL::Joint::None), to_kdl(arm.chain().T_last_camera)));
  return chain;
}

std::vector<Configuration> samples(const SerialArm& arm, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Configuration> out;
  for (int i = 0; i < n; ++i) out.push_back(arm.random_configuration(rng));
  return out;
}

// ---- FK and Jacobian

TEST(SerialArm, WamMatchesBarrettsStandardDhProduct) {
  const Isometry3 T_W_base = test_base_pose();
  const auto arm = wam(T_W_base);
  ASSERT_EQ(arm->dof(), 7);
  EXPECT_EQ(arm->name(), "wam7");
  // The palm camera: 0.15 m along the flange's z, body x (forward) = flange z.
  Isometry3 T_7_cam = Isometry3::Identity();
  T_7_cam.translation() = Vec3(0, 0, 0.15);
  T_7_cam.linear() = Eigen::AngleAxisd(-kPi / 2, Vec3::UnitY()).toRotationMatrix();
  std::vector<Isometry3> links;
  for (const Configuration& q : samples(*arm, 200, 11)) {
    const Isometry3 expected = T_W_base * wam_dh_wrist(q) * T_7_cam;
    const Isometry3 actual = arm->camera_body_pose(q);
    ASSERT_TRUE(actual.matrix().isApprox(expected.matrix(), 1e-12)) << actual.matrix() << "\n vs \n"
                                                                    << expected.matrix();
    // Link 7 is the DH wrist frame.
    arm->link_poses(q, links);
    ASSERT_EQ(links.size(), 8u);
    EXPECT_TRUE(links[7].matrix().isApprox((T_W_base * wam_dh_wrist(q)).matrix(), 1e-12));
    EXPECT_TRUE(links[0].matrix().isApprox(T_W_base.matrix()));
    EXPECT_TRUE((links[7] * arm->chain().T_last_camera).matrix().isApprox(actual.matrix(), 1e-12));
  }
  // q = 0: straight up, the camera at 0.55 + 0.3 + 0.0609 + 0.15 above the shoulder, looking up.
  const auto upright = wam();
  const Isometry3 T0 = upright->camera_body_pose(Configuration::Zero(7));
  EXPECT_TRUE(T0.translation().isApprox(Vec3(0, 0, 0.55 + 0.3 + 0.0609 + 0.15), 1e-12))
      << T0.translation().transpose();
  EXPECT_TRUE(T0.linear().col(0).isApprox(Vec3::UnitZ(), 1e-12));
}

void expect_matches_kdl(const SerialArm& arm) {
  const KDL::Chain chain = kdl_chain(arm);
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), arm.dof());
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::JntArray q_kdl(chain.getNrOfJoints());
  KDL::Jacobian J_kdl(chain.getNrOfJoints());
  SerialArm::Jacobian J;
  for (const Configuration& q : samples(arm, 300, 12)) {
    for (int i = 0; i < arm.dof(); ++i) q_kdl(i) = q[i];
    KDL::Frame F;
    ASSERT_GE(fk.JntToCart(q_kdl, F), 0);
    const Isometry3 T = arm.camera_body_pose(q);
    ASSERT_LT((T.matrix() - from_kdl(F).matrix()).cwiseAbs().maxCoeff(), 1e-9);
    // KDL's Jacobian: base (= world) frame, reference point the end of the chain (the camera
    // origin): our convention, so no changeRefPoint / changeBase is needed.
    ASSERT_GE(jac.JntToJac(q_kdl, J_kdl), 0);
    arm.camera_jacobian(q, J);
    ASSERT_EQ(J.cols(), arm.dof());
    ASSERT_LT((J - J_kdl.data).cwiseAbs().maxCoeff(), 1e-9) << J << "\n vs KDL\n" << J_kdl.data;
    EXPECT_TRUE(arm.camera_jacobian(q).isApprox(J, 0.0));
  }
}

TEST(SerialArm, WamFkAndJacobianMatchKdl) {
  expect_matches_kdl(*wam(test_base_pose()));
}
TEST(SerialArm, Arm6FkAndJacobianMatchKdl) {
  expect_matches_kdl(*arm6(test_base_pose()));
}

TEST(SerialArm, JacobianMatchesFiniteDifferences) {
  const auto arm = arm6(test_base_pose());
  const double h = 1e-6;
  for (const Configuration& q : samples(*arm, 20, 13)) {
    const SerialArm::Jacobian J = arm->camera_jacobian(q);
    const Isometry3 T = arm->camera_body_pose(q);
    for (int i = 0; i < arm->dof(); ++i) {
      Configuration qh = q;
      qh[i] += h;
      const Isometry3 Th = arm->camera_body_pose(qh);
      const Vec3 v = (Th.translation() - T.translation()) / h;
      const Eigen::AngleAxisd dR(Th.linear() * T.linear().transpose());
      const Vec3 w = dR.axis() * dR.angle() / h;
      EXPECT_LT((v - J.col(i).head<3>()).norm(), 1e-5);
      EXPECT_LT((w - J.col(i).tail<3>()).norm(), 1e-5);
    }
  }
}

// ---- Limits and sampling

TEST(SerialArm, LimitsAreInclusiveAndRandomConfigurationsInside) {
  const auto arm = wam();
  EXPECT_TRUE(arm->within_bounds(arm->lower_limits()));
  EXPECT_TRUE(arm->within_bounds(arm->upper_limits()));
  Configuration q = arm->upper_limits();
  q[3] += 1e-9;
  EXPECT_FALSE(arm->within_bounds(q));
  EXPECT_TRUE(arm->within_bounds(arm->clamp_to_limits(q)));
  q = arm->lower_limits();
  q[0] -= 1e-9;
  EXPECT_FALSE(arm->within_bounds(q));
  EXPECT_FALSE(arm->within_bounds(Configuration::Zero(6)));
  EXPECT_FALSE(arm->is_valid(Configuration::Constant(7, INFINITY)));
  for (const Configuration& s : samples(*arm, 500, 14)) EXPECT_TRUE(arm->within_bounds(s));
}

TEST(SerialArm, InterpolationIsAJointLerpInsideTheLimits) {
  const auto arm = wam();
  const Configuration a = arm->lower_limits(), b = arm->upper_limits();
  EXPECT_EQ(arm->interpolate(a, b, 0.0), a);
  EXPECT_EQ(arm->interpolate(a, b, 1.0), b);
  EXPECT_TRUE(arm->interpolate(a, b, 0.25).isApprox(0.75 * a + 0.25 * b));
  for (int k = 0; k <= 100; ++k) EXPECT_TRUE(arm->within_bounds(arm->interpolate(b, b, k / 100.0)));
}

// ---- IK

TEST(SerialArm, InverseKinematicsWithTheRollFree) {
  for (const auto& arm : {wam(test_base_pose()), arm6(test_base_pose())}) {
    std::mt19937_64 rng(15);
    std::normal_distribution<double> noise(0.0, 0.15);
    std::uniform_real_distribution<double> roll(-kPi, kPi);
    int solved = 0, total = 0;
    for (const Configuration& q : samples(*arm, 200, 16)) {
      // The target: q's optical pose turned about its optical axis by a random roll.
      Isometry3 T = arm->camera_pose(q);
      T.rotate(Eigen::AngleAxisd(roll(rng), Vec3::UnitZ()));
      Configuration seed = q;
      for (int i = 0; i < arm->dof(); ++i) seed[i] += noise(rng);
      const auto ik = arm->configuration_for_camera_pose(T, seed);
      ++total;
      if (!ik) continue;
      ++solved;
      ASSERT_TRUE(arm->within_bounds(*ik));
      const SerialArm::CameraPoseError e = arm->camera_pose_error(*ik, T);
      EXPECT_LE(e.position_m, arm->config().ik_position_tolerance_m);
      EXPECT_LE(e.direction_rad, arm->config().ik_direction_tolerance_rad);
      // The same call gives the same bits (replays).
      const auto again = arm->configuration_for_camera_pose(T, seed);
      ASSERT_TRUE(again.has_value());
      EXPECT_EQ(*again, *ik);
    }
    // Every target is reachable (q reaches it); the restarts find nearly all.
    EXPECT_GE(solved, total - 2) << arm->name();
  }
}

TEST(SerialArm, InverseKinematicsStaysNearTheSeed) {
  const auto arm = wam();
  std::mt19937_64 rng(17);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (const Configuration& q : samples(*arm, 50, 18)) {
    // Seeded with the answer: the answer.
    const auto same = arm->configuration_for_camera_pose(arm->camera_pose(q), q);
    ASSERT_TRUE(same.has_value());
    EXPECT_EQ(*same, q);
    // A target nearby: a configuration nearby.
    Configuration q2 = q;
    for (int i = 0; i < 7; ++i) q2[i] += noise(rng);
    q2 = arm->clamp_to_limits(q2);
    const auto near = arm->configuration_for_camera_pose(arm->camera_pose(q2), q);
    ASSERT_TRUE(near.has_value());
    EXPECT_LT((*near - q).norm(), 0.3);
  }
}

// Far targets: the free roll of the answer is turned back to the seed camera's. The WAM's last
// joint turns the camera about its optical axis, so that joint alone turns (the rest of the
// solution is the one without the alignment), unless its limit is in the way.
TEST(SerialArm, InverseKinematicsKeepsTheSeedsRoll) {
  SerialArmConfig config;
  config.ik_keeps_seed_roll = true;
  const auto arm = SerialArm::from_urdf(source_path("config/robots/wam7.urdf"), "camera", config);
  const auto free_roll = wam();
  const std::vector<Configuration> qs = samples(*arm, 41, 29);
  int restarted = 0, kept = 0;
  for (std::size_t k = 0; k + 1 < qs.size(); ++k) {
    const Configuration& seed = qs[k];
    const Isometry3 target = arm->camera_pose(qs[k + 1]);
    const auto q = arm->configuration_for_camera_pose(target, seed);
    const auto q_free = free_roll->configuration_for_camera_pose(target, seed);
    ASSERT_TRUE(q.has_value());
    ASSERT_TRUE(q_free.has_value());
    EXPECT_EQ(q->head(6), q_free->head(6));
    const Vec3 d = target.linear().col(2);
    Vec3 y_seed = arm->camera_body_pose(seed).linear().col(1);
    y_seed = (y_seed - y_seed.dot(d) * d).normalized();
    const Vec3 y = arm->camera_body_pose(*q).linear().col(1);
    // Within what the IK's direction tolerance (1e-3 rad) leaves of the axis.
    const bool roll_kept = y.dot(y_seed) > std::cos(2e-3);
    kept += roll_kept;
    restarted += (*q - seed).cwiseAbs().maxCoeff() > 0.5;
    // Where the roll was not kept, the last joint stands at a limit.
    if (!roll_kept) {
      EXPECT_TRUE((*q)[6] == arm->lower_limits()[6] || (*q)[6] == arm->upper_limits()[6]);
    }
  }
  EXPECT_GT(restarted, 10);  // the far targets were far
  EXPECT_GE(kept, 38);       // of 40 (40 seen; without the alignment: 12)
}

TEST(SerialArm, InverseKinematicsOfUnreachablePoses) {
  const auto arm = wam();
  Isometry3 far = Isometry3::Identity();
  far.translation() = Vec3(3.0, 0.0, 0.5);
  EXPECT_FALSE(arm->configuration_for_camera_pose(far, Configuration::Zero(7)).has_value());
  Isometry3 bad = Isometry3::Identity();
  bad.linear() *= 2.0;
  EXPECT_FALSE(arm->configuration_for_camera_pose(bad, Configuration::Zero(7)).has_value());
  // A seed of the wrong size is ignored (the middle of the limits is used).
  const Configuration q = Configuration::Constant(7, 0.3);
  EXPECT_TRUE(
      arm->configuration_for_camera_pose(arm->camera_pose(q), Configuration::Zero(3)).has_value());
}

// ---- Collision geometry

// Points inside a URDF shape (its frame).
std::vector<Vec3> points_in(const LinkShape& s, std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> out;
  while (static_cast<int>(out.size()) < n) {
    const Vec3 x(u(rng), u(rng), u(rng));
    Vec3 p;
    switch (s.kind) {
      case LinkShape::Kind::kSphere:
        if (x.norm() > 1.0) continue;
        p = x * s.size_m.x();
        break;
      case LinkShape::Kind::kCylinder:
        if (x.head<2>().norm() > 1.0) continue;
        p = Vec3(x.x() * s.size_m.x(), x.y() * s.size_m.x(), x.z() * 0.5 * s.size_m.y());
        break;
      case LinkShape::Kind::kBox:
        p = 0.5 * x.cwiseProduct(s.size_m);
        break;
    }
    out.push_back(p);
  }
  // The corners / rims too: the extremes a covering is most likely to miss.
  if (s.kind == LinkShape::Kind::kBox) {
    for (int c = 0; c < 8; ++c) {
      out.push_back(0.5 *
                    Vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1).cwiseProduct(s.size_m));
    }
  } else if (s.kind == LinkShape::Kind::kCylinder) {
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * kPi * k / 16;
      for (double z : {-0.5, 0.5}) {
        out.push_back(
            Vec3(s.size_m.x() * std::cos(a), s.size_m.x() * std::sin(a), z * s.size_m.y()));
      }
    }
  }
  for (Vec3& p : out) p = s.T_L_S * p;
  return out;
}

TEST(SerialArm, EveryLinksShapesAreInsideItsSpheres) {
  for (const auto& arm : {wam(), arm6()}) {
    std::mt19937_64 rng(19);
    for (int l = 0; l < arm->link_count(); ++l) {
      const auto& shapes = l == 0 ? arm->chain().base_collision
                                  : arm->chain().joints[static_cast<std::size_t>(l - 1)].collision;
      EXPECT_EQ(shapes.empty(), arm->link_spheres(l).empty()) << arm->link_name(l);
      for (const LinkShape& s : shapes) {
        for (const Vec3& p : points_in(s, rng, 300)) {
          bool inside = false;
          for (const LinkSphere& sp : arm->link_spheres(l)) {
            // Covered without the padding (the padding is a margin on top).
            inside |=
                (p - sp.center_L).norm() <= sp.radius_m - arm->config().sphere_padding_m + 1e-12;
          }
          ASSERT_TRUE(inside) << arm->name() << " link " << arm->link_name(l) << " point "
                              << p.transpose();
        }
      }
    }
  }
}

TEST(SerialArm, CollisionSpheresFollowTheLinks) {
  const auto arm = wam(test_base_pose());
  std::vector<CollisionSphere> spheres;
  std::vector<Isometry3> links;
  std::size_t count = 0;
  for (int l = 0; l < arm->link_count(); ++l) count += arm->link_spheres(l).size();
  for (const Configuration& q : samples(*arm, 20, 20)) {
    arm->collision_spheres(q, spheres);
    ASSERT_EQ(spheres.size(), count);
    const CollisionSphere* data = spheres.data();
    arm->collision_spheres(q, spheres);
    EXPECT_EQ(spheres.data(), data);  // refilled in place
    arm->link_poses(q, links);
    std::size_t k = 0;
    for (int l = 0; l < arm->link_count(); ++l) {
      for (const LinkSphere& s : arm->link_spheres(l)) {
        EXPECT_TRUE(
            spheres[k].center_W.isApprox(links[static_cast<std::size_t>(l)] * s.center_L, 1e-12));
        EXPECT_DOUBLE_EQ(spheres[k].radius_m, s.radius_m);
        ++k;
      }
    }
  }
}

TEST(SerialArm, SelfCollision) {
  const auto arm = wam();
  EXPECT_FALSE(arm->in_self_collision(Configuration::Zero(7)));
  // Adjacent links are never checked; most non-adjacent pairs are.
  EXPECT_FALSE(arm->self_collision_checked(3, 4));
  EXPECT_TRUE(arm->self_collision_checked(3, 7));
  EXPECT_TRUE(arm->self_collision_checked(0, 7));
  // Elbow folded fully back: the hand comes down on the upper arm.
  Configuration folded = Configuration::Zero(7);
  folded[3] = 3.1;
  EXPECT_TRUE(arm->in_self_collision(folded));
  // Shoulder pitched down to the limit and the elbow folded back: the forearm reaches the base.
  Configuration down = Configuration::Zero(7);
  down[1] = 2.0;
  down[3] = 2.6;
  EXPECT_TRUE(arm->in_self_collision(down));

  // The slow reference: every checked pair of spheres, no broad phase.
  std::vector<CollisionSphere> spheres;
  int colliding = 0;
  for (const Configuration& q : samples(*arm, 400, 21)) {
    arm->collision_spheres(q, spheres);
    bool expected = false;
    std::size_t a0 = 0;
    for (int a = 0; a < arm->link_count(); ++a) {
      const std::size_t a1 = a0 + arm->link_spheres(a).size();
      std::size_t b0 = 0;
      for (int b = 0; b < arm->link_count(); ++b) {
        const std::size_t b1 = b0 + arm->link_spheres(b).size();
        if (b >= a + 2 && arm->self_collision_checked(a, b)) {
          for (std::size_t s = a0; s < a1; ++s) {
            for (std::size_t t = b0; t < b1; ++t) {
              expected |=
                  (spheres[s].center_W - spheres[t].center_W).norm() <
                  spheres[s].radius_m + spheres[t].radius_m - arm->config().self_collision_margin_m;
            }
          }
        }
        b0 = b1;
      }
      a0 = a1;
    }
    EXPECT_EQ(arm->in_self_collision(q), expected) << q.transpose();
    colliding += expected ? 1 : 0;
  }
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, 400);

  // Ignored pairs by name.
  SerialArmConfig config;
  config.self_collision_ignored_links = {{"wam_link3", "camera"}, {"wam_link3", "wam_link6"}};
  const SerialArm relaxed(arm->chain(), config);
  EXPECT_FALSE(relaxed.self_collision_checked(3, 7));
  EXPECT_FALSE(relaxed.self_collision_checked(3, 6));
  config.self_collision_ignored_links = {{"nope", "camera"}};
  EXPECT_THROW(SerialArm(arm->chain(), config), std::invalid_argument);
}

TEST(SerialArm, Arm6ZeroConfigurationIsFree) {
  EXPECT_FALSE(arm6()->in_self_collision(Configuration::Zero(6)));
}

// ---- Motion checks and path length

// Points of the collision geometry in link frames: sphere centres and the six extreme points of
// each sphere, plus the camera origin.
std::vector<std::pair<int, Vec3>> geometry_points(const SerialArm& arm) {
  std::vector<std::pair<int, Vec3>> out;
  for (int l = 0; l < arm.link_count(); ++l) {
    for (const LinkSphere& s : arm.link_spheres(l)) {
      out.push_back({l, s.center_L});
      for (int k = 0; k < 3; ++k) {
        out.push_back({l, s.center_L + s.radius_m * Vec3::Unit(k)});
        out.push_back({l, s.center_L - s.radius_m * Vec3::Unit(k)});
      }
    }
  }
  out.push_back({arm.dof(), arm.chain().T_last_camera.translation()});
  return out;
}

TEST(SerialArm, MotionCheckStepsBoundEveryPointsDisplacement) {
  for (const auto& arm : {wam(test_base_pose()), arm6()}) {
    const auto qs = samples(*arm, 40, 22);
    const auto points = geometry_points(*arm);
    std::vector<Isometry3> L0, L1;
    for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
      const Configuration& a = qs[i];
      const Configuration b = a + 0.1 * (qs[i + 1] - a);  // motions of view-selection size
      const double voxel = i % 3 == 0 ? 0.01 : 0.05, t_max = i % 2 == 0 ? 1.0 : 0.6;
      const int steps = arm->motion_check_steps(a, b, t_max, voxel);
      ASSERT_GE(steps, 1);
      const double spacing = std::min(arm->config().check_spacing_m, 0.5 * voxel);
      double worst = 0.0;
      arm->link_poses(a, L0);
      for (int k = 1; k <= steps; ++k) {
        arm->link_poses(arm->interpolate(a, b, t_max * k / steps), L1);
        for (const auto& [l, p] : points) {
          const std::size_t li = static_cast<std::size_t>(l);
          worst = std::max(worst, (L1[li] * p - L0[li] * p).norm());
        }
        L0.swap(L1);
      }
      EXPECT_LE(worst, spacing + 1e-12) << arm->name() << " steps " << steps;
      // The bound is an upper bound, but not absurdly loose: within 10x of the worst motion.
      EXPECT_LE(steps, std::ceil(10.0 * worst * steps / spacing) + 1) << arm->name();
    }
    EXPECT_EQ(arm->motion_check_steps(qs[0], qs[0], 1.0, 0.02), 1);
  }
}

TEST(SerialArm, PathLengthIntegratesTheCameraPath) {
  const auto arm = wam();
  const auto qs = samples(*arm, 20, 23);
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    const Configuration& a = qs[i];
    const Configuration& b = qs[i + 1];
    const double length = arm->path_length(a, b);
    EXPECT_GE(length + 1e-12, arm->distance(a, b));
    EXPECT_NEAR(length, arm->path_length(b, a), 1e-9 * length);
    // A fine reference sum.
    double fine = 0.0;
    const int n = 4000;
    Isometry3 prev = arm->camera_body_pose(a);
    for (int k = 1; k <= n; ++k) {
      const Isometry3 next =
          arm->camera_body_pose(arm->interpolate(a, b, static_cast<double>(k) / n));
      fine += pose_distance_me(prev, next);
      prev = next;
    }
    EXPECT_NEAR(length, fine, 2e-3 * fine);
    // parameter_at: monotonic, ends at 0 and 1, and the prefix path has the asked length.
    EXPECT_EQ(arm->parameter_at(a, b, 0.0), 0.0);
    EXPECT_EQ(arm->parameter_at(a, b, 1.0), 1.0);
    double last_t = 0.0;
    for (double f : {0.1, 0.25, 0.5, 0.75, 0.9}) {
      const double t = arm->parameter_at(a, b, f);
      EXPECT_GT(t, last_t);
      last_t = t;
      const double prefix = arm->path_length(a, arm->interpolate(a, b, t));
      EXPECT_NEAR(prefix, f * length, 0.01 * length) << f;
    }
  }
}

TEST(SerialArm, KinematicsAndCollisionChecksDoNotAllocate) {
#if VANTAGE_COUNT_MALLOC
  const auto arm = wam(test_base_pose());
  const auto qs = samples(*arm, 20, 28);
  std::vector<Isometry3> links;
  std::vector<CollisionSphere> spheres;
  SerialArm::Jacobian J(6, arm->dof());
  arm->link_poses(qs[0], links);  // capacity
  arm->collision_spheres(qs[0], spheres);
  double sink = 0.0;
  g_mallocs = 0;
  g_counting = true;
  for (const Configuration& q : qs) {
    sink += arm->camera_body_pose(q).translation().x();
    arm->link_poses(q, links);
    arm->camera_jacobian(q, J);
    arm->collision_spheres(q, spheres);
    sink += arm->in_self_collision(q) ? 1.0 : 0.0;
    sink += arm->motion_check_steps(q, qs[0], 1.0, 0.02);
  }
  g_counting = false;
  EXPECT_EQ(g_mallocs.load(), 0) << sink;
  // The guard works: a VectorXd allocates (a Configuration, inline, does not).
  g_counting = true;
  Eigen::VectorXd copy = qs[0];
  g_counting = false;
  EXPECT_GT(g_mallocs.load(), 0) << copy.sum();
#else
  GTEST_SKIP() << "malloc counting is off under the sanitizers";
#endif
}

TEST(SerialArm, InverseKinematicsIsThreadSafeAndDeterministic) {
  const auto arm = wam();
  const auto qs = samples(*arm, 41, 29);
  std::vector<std::optional<Configuration>> reference;
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    reference.push_back(arm->configuration_for_camera_pose(arm->camera_pose(qs[i + 1]), qs[i]));
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 3; ++rep) {
        for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
          const auto r = arm->configuration_for_camera_pose(arm->camera_pose(qs[i + 1]), qs[i]);
          if (r.has_value() != reference[i].has_value() || (r && *r != *reference[i])) {
            ++mismatches[static_cast<std::size_t>(t)];
          }
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

TEST(SerialArm, RejectsBadConfig) {
  const SerialChain chain = load_urdf_chain(source_path("config/robots/wam7.urdf"));
  SerialArmConfig c;
  c.check_spacing_m = 0.0;
  EXPECT_THROW(SerialArm(chain, c), std::invalid_argument);
  c = {};
  c.ik_position_tolerance_m = -1.0;
  EXPECT_THROW(SerialArm(chain, c), std::invalid_argument);
  SerialChain empty = chain;
  empty.joints.clear();
  EXPECT_THROW(SerialArm(empty, {}), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::robot
