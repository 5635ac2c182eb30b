// The conformance test every RobotModel must pass. To add a model, add a factory to
// kRobotModels at the bottom; every TEST_P below then runs on it. Models: the free-flyer, the
// shipped WAM (config/robots/wam7.urdf) and the arm6 test fixture (tests/robot/data/arm6.urdf).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <random>

#include "vantage/robot/free_flyer.hpp"
#include "vantage/robot/robot_model.hpp"
#include "vantage/robot/serial_arm.hpp"

namespace vantage::robot {
namespace {

// Points of the robot's own body (world frame) at q: what its collision geometry must cover.
using BodyPointSampler =
    std::function<std::vector<Vec3>(const RobotModel&, const Configuration&, std::mt19937_64&)>;

struct RobotModelFactory {
  std::string name;
  std::function<RobotModelPtr()> make;
  BodyPointSampler body_points;
};
void PrintTo(const RobotModelFactory& f, std::ostream* os) {
  *os << f.name;
}

class RobotModelConformance : public ::testing::TestWithParam<RobotModelFactory> {
 protected:
  void SetUp() override { model_ = GetParam().make(); }
  // Random configurations within bounds.
  std::vector<Configuration> samples(int n, std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::vector<Configuration> out;
    for (int i = 0; i < n; ++i) out.push_back(model_->random_configuration(rng));
    return out;
  }
  RobotModelPtr model_;
};

TEST_P(RobotModelConformance, RandomConfigurationsAreValidAndWithinBounds) {
  for (const Configuration& q : samples(200, 1)) {
    ASSERT_EQ(q.size(), model_->configuration_size());
    ASSERT_TRUE(model_->is_valid(q));
    ASSERT_TRUE(model_->within_bounds(q));
    ASSERT_TRUE(is_valid_pose(model_->camera_body_pose(q)));
    ASSERT_TRUE(is_valid_pose(model_->camera_pose(q)));
  }
  EXPECT_FALSE(model_->is_valid(Configuration::Constant(model_->configuration_size(), NAN)));
  EXPECT_FALSE(model_->is_valid(Configuration::Zero(model_->configuration_size() + 1)));
}

TEST_P(RobotModelConformance, CameraPoseIsBodyPoseInTheOpticalConvention) {
  for (const Configuration& q : samples(50, 2)) {
    const Isometry3 B = model_->camera_body_pose(q), C = model_->camera_pose(q);
    EXPECT_TRUE(C.translation().isApprox(B.translation(), 1e-12));
    // Optical z (forward) = body x; optical x (right) = -body y.
    EXPECT_TRUE(C.linear().col(2).isApprox(B.linear().col(0), 1e-12));
    EXPECT_TRUE(C.linear().col(0).isApprox(-B.linear().col(1), 1e-12));
  }
}

TEST_P(RobotModelConformance, DistanceIsAMetricInMeterEquivalents) {
  const auto qs = samples(30, 3);
  for (std::size_t i = 0; i < qs.size(); ++i) {
    EXPECT_NEAR(model_->distance(qs[i], qs[i]), 0.0, 1e-9);
    for (std::size_t j = 0; j < qs.size(); ++j) {
      const double d = model_->distance(qs[i], qs[j]);
      EXPECT_GE(d, 0.0);
      EXPECT_NEAR(d, model_->distance(qs[j], qs[i]), 1e-9);
      const std::size_t k = (i + j + 1) % qs.size();
      EXPECT_LE(model_->distance(qs[i], qs[k]), d + model_->distance(qs[j], qs[k]) + 1e-9);
    }
  }
}

TEST_P(RobotModelConformance, DistanceBoundsTheCameraMotionOfEquationOne) {
  // The distance is at least the camera translation (the arm may add joint terms, never less).
  const auto qs = samples(40, 4);
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    const Isometry3 a = model_->camera_pose(qs[i]), b = model_->camera_pose(qs[i + 1]);
    EXPECT_GE(model_->distance(qs[i], qs[i + 1]) + 1e-9,
              (a.translation() - b.translation()).norm());
  }
}

TEST_P(RobotModelConformance, InterpolationHitsTheEndpointsAndIsContinuous) {
  const auto qs = samples(20, 5);
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    const Configuration& a = qs[i];
    const Configuration& b = qs[i + 1];
    EXPECT_NEAR(model_->distance(model_->interpolate(a, b, 0.0), a), 0.0, 1e-9);
    EXPECT_NEAR(model_->distance(model_->interpolate(a, b, 1.0), b), 0.0, 1e-9);
    const double total = model_->distance(a, b);
    const double length = model_->path_length(a, b);
    Configuration prev = a;
    double path = 0.0;
    const int steps = 50;
    for (int s = 1; s <= steps; ++s) {
      const Configuration q = model_->interpolate(a, b, static_cast<double>(s) / steps);
      ASSERT_TRUE(model_->is_valid(q));
      EXPECT_TRUE(model_->within_bounds(q));  // bounds are convex in configuration space
      const double step = model_->distance(prev, q);
      EXPECT_LE(step, 4.0 * length / steps + 1e-9) << "jump at t = " << s;
      path += step;
      prev = q;
    }
    EXPECT_GE(path + 1e-9, total);
  }
}

TEST_P(RobotModelConformance, InverseKinematicsReproducesReachablePoses) {
  // The camera position and optical axis (the arms leave the roll about the optical axis free),
  // within the arms' default tolerances (1e-4 m, 1e-3 rad).
  for (const Configuration& q : samples(30, 6)) {
    const Isometry3 T = model_->camera_pose(q);
    const auto ik = model_->configuration_for_camera_pose(T, q);
    ASSERT_TRUE(ik.has_value());
    EXPECT_TRUE(model_->within_bounds(*ik));
    const Isometry3 T_ik = model_->camera_pose(*ik);
    EXPECT_LE((T_ik.translation() - T.translation()).norm(), 1e-4 + 1e-12);
    EXPECT_LE(std::acos(std::clamp(T_ik.linear().col(2).dot(T.linear().col(2)), -1.0, 1.0)),
              1e-3 + 1e-9);
  }
}

TEST_P(RobotModelConformance, InverseKinematicsFromAnotherSeed) {
  const auto qs = samples(20, 24);
  int solved = 0;
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    const Isometry3 T = model_->camera_pose(qs[i + 1]);
    const auto ik = model_->configuration_for_camera_pose(T, qs[i]);
    if (!ik) continue;
    ++solved;
    EXPECT_TRUE(model_->within_bounds(*ik));
    EXPECT_LE((model_->camera_pose(*ik).translation() - T.translation()).norm(), 1e-4 + 1e-12);
    // Deterministic: the same call, the same bits.
    EXPECT_EQ(*model_->configuration_for_camera_pose(T, qs[i]), *ik);
  }
  EXPECT_GE(solved, static_cast<int>(qs.size()) - 2);
}

TEST_P(RobotModelConformance, ViewDistanceIsWhatReachingTheViewCosts) {
  // view_distance_me (what distance valuations rank candidate views by) is zero for the pose
  // the camera has, and is eq. 1 to the camera pose that IK reaches for the view, within IK's
  // tolerances: the free-flyer takes the view's roll, an arm keeps its own (the roll is free).
  const auto qs = samples(20, 31);
  int solved = 0;
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    const Isometry3 T_a = model_->camera_pose(qs[i]);
    const Isometry3 T_b = model_->camera_pose(qs[i + 1]);
    EXPECT_NEAR(model_->view_distance_me(T_a, T_a), 0.0, 1e-7);
    const double d = model_->view_distance_me(T_a, T_b);
    EXPECT_GE(d, (T_a.translation() - T_b.translation()).norm() - 1e-12);
    EXPECT_LE(d, pose_distance_me(T_a, T_b) + 1e-12);
    const auto q = model_->configuration_for_camera_pose(T_b, qs[i]);
    if (!q) continue;
    ++solved;
    EXPECT_LE(d, pose_distance_me(T_a, model_->camera_pose(*q)) + 1e-3);
  }
  EXPECT_GE(solved, static_cast<int>(qs.size()) - 3);
}

TEST_P(RobotModelConformance, PathLengthAndParameterAtAreConsistent) {
  const auto qs = samples(15, 25);
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    const Configuration& a = qs[i];
    const Configuration& b = qs[i + 1];
    const double length = model_->path_length(a, b);
    EXPECT_GE(length + 1e-9, model_->distance(a, b));
    EXPECT_NEAR(model_->path_length(a, a), 0.0, 1e-9);
    EXPECT_EQ(model_->parameter_at(a, b, 0.0), 0.0);
    EXPECT_EQ(model_->parameter_at(a, b, 1.0), 1.0);
    double last = 0.0;
    for (double f : {0.2, 0.4, 0.6, 0.8}) {
      const double t = model_->parameter_at(a, b, f);
      EXPECT_GE(t, last);
      EXPECT_LE(t, 1.0);
      last = t;
      // The prefix of the path up to t has the asked share of the length.
      EXPECT_NEAR(model_->path_length(a, model_->interpolate(a, b, t)), f * length,
                  0.01 * length + 1e-9);
    }
    const int steps = model_->motion_check_steps(a, b, 1.0, 0.02);
    EXPECT_GE(steps, 1);
    EXPECT_GE(steps, model_->motion_check_steps(a, b, 0.5, 0.02));
    EXPECT_GE(model_->motion_check_steps(a, b, 1.0, 0.01), steps);
  }
}

TEST_P(RobotModelConformance, CollisionGeometryCoversTheBody) {
  std::mt19937_64 rng(26);
  std::vector<CollisionSphere> spheres;
  for (const Configuration& q : samples(10, 27)) {
    model_->collision_spheres(q, spheres);
    for (const Vec3& p : GetParam().body_points(*model_, q, rng)) {
      bool inside = false;
      for (const CollisionSphere& s : spheres) {
        inside |= (p - s.center_W).norm() <= s.radius_m + 1e-9;
      }
      ASSERT_TRUE(inside) << p.transpose();
    }
  }
}

TEST_P(RobotModelConformance, CollisionGeometryIsNonEmptyAndContainsTheCamera) {
  std::vector<CollisionSphere> spheres;
  for (const Configuration& q : samples(30, 7)) {
    model_->collision_spheres(q, spheres);
    ASSERT_FALSE(spheres.empty());
    bool covers_camera = false;
    for (const CollisionSphere& s : spheres) {
      EXPECT_GT(s.radius_m, 0.0);
      EXPECT_TRUE(s.center_W.allFinite());
      covers_camera |=
          (s.center_W - model_->camera_pose(q).translation()).norm() <= s.radius_m + 1e-9;
    }
    EXPECT_TRUE(covers_camera);
  }
}

std::vector<Vec3> free_flyer_points(const RobotModel& model, const Configuration& q,
                                    std::mt19937_64& rng) {
  const double r = dynamic_cast<const FreeFlyer&>(model).config().radius_m;
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> out;
  for (int i = 0; i < 200; ++i) {
    const Vec3 dir = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
    out.push_back(q.head<3>() + r * std::cbrt(unit(rng)) * dir);
  }
  return out;
}

// Points sampled inside the URDF shapes of every link (sphere, cylinder, box), in the world.
std::vector<Vec3> serial_arm_points(const RobotModel& model, const Configuration& q,
                                    std::mt19937_64& rng) {
  const auto& arm = dynamic_cast<const SerialArm&>(model);
  std::vector<Isometry3> T_W_L;
  arm.link_poses(q, T_W_L);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> out;
  for (int l = 0; l < arm.link_count(); ++l) {
    const auto& shapes = l == 0 ? arm.chain().base_collision
                                : arm.chain().joints[static_cast<std::size_t>(l - 1)].collision;
    for (const LinkShape& s : shapes) {
      for (int n = 0; n < 100;) {
        const Vec3 x(u(rng), u(rng), u(rng));
        Vec3 p_S;
        if (s.kind == LinkShape::Kind::kSphere) {
          if (x.norm() > 1.0) continue;
          p_S = s.size_m.x() * x;
        } else if (s.kind == LinkShape::Kind::kCylinder) {
          if (x.head<2>().norm() > 1.0) continue;
          p_S = Vec3(s.size_m.x() * x.x(), s.size_m.x() * x.y(), 0.5 * s.size_m.y() * x.z());
        } else {
          p_S = 0.5 * s.size_m.cwiseProduct(x);
        }
        out.push_back(T_W_L[static_cast<std::size_t>(l)] * (s.T_L_S * p_S));
        ++n;
      }
    }
  }
  return out;
}

std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(VANTAGE_SOURCE_DIR) / relative;
}

const RobotModelFactory kRobotModels[] = {
    {"free_flyer",
     [] {
       return std::make_shared<FreeFlyer>(
           FreeFlyerConfig{Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)}, 0.1});
     },
     free_flyer_points},
    {"wam7",
     [] {
       SerialArmConfig config;
       config.T_W_base = make_pose(Vec3(0.0, 0.0, 0.9), Vec3::Zero());
       return SerialArm::from_urdf(source_path("config/robots/wam7.urdf"), "camera", config);
     },
     serial_arm_points},
    {"arm6",
     [] {
       SerialArmConfig config;
       config.T_W_base = make_pose(Vec3(0.2, -0.1, 0.5), Vec3(0.0, 0.0, 0.4));
       return SerialArm::from_urdf(source_path("tests/robot/data/arm6.urdf"), "camera", config);
     },
     serial_arm_points},
};

INSTANTIATE_TEST_SUITE_P(AllRobotModels, RobotModelConformance, ::testing::ValuesIn(kRobotModels),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace vantage::robot
