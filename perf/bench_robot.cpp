// bench_robot: the URDF arm model on the shipped WAM (config/robots/wam7.urdf): forward
// kinematics, the camera Jacobian, and IK side by side with KDL's ChainIkSolverPos_LMA (Debian's
// liborocos-kdl-dev) on the same poses and seeds.
//
// The poses: a random walk through the joint limits (kWalkSteps steps, each joint moves by a
// normal kWalkSigmaRad, reflected at its limits), the target of step k the camera optical pose
// FK(q_k). Each solver is seeded with its own previous solution (the robot went there), or with
// the previous walk configuration when its previous solve failed: the way view selection asks,
// targets near where the arm is.
// - SerialArm::configuration_for_camera_pose: camera position + optical axis (the roll about the
//   optical axis is free), tolerances 1e-4 m and 1e-3 rad, restarts included.
// - KDL ChainIkSolverPos_LMA: the full 6-D pose (KDL has no free roll), weights L = (1, 1, 1,
//   0.1, 0.1, 0.1) and eps = 1e-4, i.e. the same 1e-4 m / 1e-3 rad; it knows no joint limits, so
//   a solve counts as a success when it converged and its result, revolute joints wrapped by
//   multiples of 2 pi, lies within the limits.
// Also far targets: FK of independent random configurations, seeded from the walk's
// configuration (ik_far_*; the first solve of a new view far from the arm).
// Timings: wall clock per solve, medians; the machine is shared and noisy.
// Ends with the `summary: <key> = <value>` lines.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <memory>
#include <random>
#include <vector>

#include "bench_util.hpp"
#include "vantage/robot/serial_arm.hpp"

namespace {

using vantage::Isometry3;
using vantage::Mat3;
using vantage::Vec3;
using vantage::perf::Clock;
using vantage::perf::median;
using vantage::robot::Configuration;
using vantage::robot::SerialArm;

constexpr int kWalkSteps = 2000;
constexpr double kWalkSigmaRad = 0.1;
constexpr int kFarTargets = 500;
constexpr double kTwoPi = 6.283185307179586;

std::shared_ptr<const SerialArm> wam() {
  static const auto arm =
      SerialArm::from_urdf(vantage::perf::source_file("config/robots/wam7.urdf"));
  return arm;
}

KDL::Frame to_kdl(const Isometry3& T) {
  const Mat3& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

// The same chain for KDL, world -> camera body frame.
KDL::Chain kdl_chain(const SerialArm& arm) {
  KDL::Chain chain;
  chain.addSegment(
      KDL::Segment("world_to_base", KDL::Joint(KDL::Joint::None), to_kdl(arm.config().T_W_base)));
  for (const auto& j : arm.chain().joints) {
    const KDL::Frame F = to_kdl(j.T_parent_joint);
    const KDL::Vector axis = F.M * KDL::Vector(j.axis_J.x(), j.axis_J.y(), j.axis_J.z());
    chain.addSegment(KDL::Segment(
        j.child_link,
        KDL::Joint(j.name, F.p, axis,
                   j.type == vantage::robot::JointType::kRevolute ? KDL::Joint::RotAxis
                                                                  : KDL::Joint::TransAxis),
        F));
  }
  chain.addSegment(
      KDL::Segment("camera", KDL::Joint(KDL::Joint::None), to_kdl(arm.chain().T_last_camera)));
  return chain;
}

// The random walk and its target poses (optical frame for SerialArm, body frame for KDL).
struct Walk {
  std::vector<Configuration> q;
  std::vector<Isometry3> T_W_C;
};

const Walk& walk() {
  static const Walk w = [] {
    const SerialArm& arm = *wam();
    std::mt19937_64 rng(2024);
    std::normal_distribution<double> step(0.0, kWalkSigmaRad);
    Walk out;
    Configuration q = arm.random_configuration(rng);
    for (int k = 0; k < kWalkSteps; ++k) {
      for (int i = 0; i < arm.dof(); ++i) {
        double x = q[i] + step(rng);
        const double lo = arm.lower_limits()[i], hi = arm.upper_limits()[i];
        if (x > hi) x = 2 * hi - x;  // reflect
        if (x < lo) x = 2 * lo - x;
        q[i] = std::clamp(x, lo, hi);
      }
      out.q.push_back(q);
      out.T_W_C.push_back(arm.camera_pose(q));
    }
    return out;
  }();
  return w;
}

double us_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// ---- Google Benchmark table

void BM_WamFk(benchmark::State& state) {
  const SerialArm& arm = *wam();
  const Walk& w = walk();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm.camera_body_pose(w.q[k]));
    k = (k + 1) % w.q.size();
  }
}
BENCHMARK(BM_WamFk);

void BM_WamJacobian(benchmark::State& state) {
  const SerialArm& arm = *wam();
  const Walk& w = walk();
  SerialArm::Jacobian J(6, arm.dof());
  std::size_t k = 0;
  for (auto _ : state) {
    arm.camera_jacobian(w.q[k], J);
    benchmark::DoNotOptimize(J.data());
    k = (k + 1) % w.q.size();
  }
}
BENCHMARK(BM_WamJacobian);

void BM_KdlFk(benchmark::State& state) {
  const KDL::Chain chain = kdl_chain(*wam());
  KDL::ChainFkSolverPos_recursive fk(chain);
  const Walk& w = walk();
  std::vector<KDL::JntArray> qs;
  for (const Configuration& q : w.q) {
    KDL::JntArray j(chain.getNrOfJoints());
    j.data = q;
    qs.push_back(j);
  }
  KDL::Frame F;
  std::size_t k = 0;
  for (auto _ : state) {
    fk.JntToCart(qs[k], F);
    benchmark::DoNotOptimize(F.p.data);
    k = (k + 1) % qs.size();
  }
}
BENCHMARK(BM_KdlFk);

void BM_WamSelfCollision(benchmark::State& state) {
  const SerialArm& arm = *wam();
  const Walk& w = walk();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm.in_self_collision(w.q[k]));
    k = (k + 1) % w.q.size();
  }
}
BENCHMARK(BM_WamSelfCollision);

void BM_WamIkWalkStep(benchmark::State& state) {
  const SerialArm& arm = *wam();
  const Walk& w = walk();
  Configuration seed = w.q[0];
  std::size_t k = 1;
  for (auto _ : state) {
    const auto ik = arm.configuration_for_camera_pose(w.T_W_C[k], seed);
    seed = ik ? *ik : w.q[k - 1];
    k = k + 1 < w.q.size() ? k + 1 : 1;
  }
}
BENCHMARK(BM_WamIkWalkStep)->Unit(benchmark::kMicrosecond);

// ---- The summary runs

struct IkStats {
  int solved = 0, total = 0;
  std::vector<double> us;
};

IkStats run_vantage(const std::vector<Isometry3>& targets,
                    const std::vector<Configuration>& fallback_seeds, bool chain_seeds) {
  const SerialArm& arm = *wam();
  IkStats s;
  Configuration seed = fallback_seeds[0];
  for (std::size_t k = 1; k < targets.size(); ++k) {
    if (!chain_seeds) seed = fallback_seeds[k - 1];
    const auto t0 = Clock::now();
    const auto ik = arm.configuration_for_camera_pose(targets[k], seed);
    const auto t1 = Clock::now();
    s.us.push_back(us_between(t0, t1));
    ++s.total;
    if (ik) {
      const auto e = arm.camera_pose_error(*ik, targets[k]);
      if (arm.within_bounds(*ik) && e.position_m <= arm.config().ik_position_tolerance_m &&
          e.direction_rad <= arm.config().ik_direction_tolerance_rad) {
        ++s.solved;
      }
      seed = *ik;
    } else {
      seed = fallback_seeds[k - 1];
    }
  }
  return s;
}

// Wraps revolute joints into the limits by multiples of 2 pi where possible; true when within.
bool wrap_into_limits(const SerialArm& arm, Configuration& q) {
  for (int i = 0; i < arm.dof(); ++i) {
    const double lo = arm.lower_limits()[i], hi = arm.upper_limits()[i];
    if (arm.chain().joints[static_cast<std::size_t>(i)].type ==
        vantage::robot::JointType::kRevolute) {
      q[i] = lo + std::fmod(std::fmod(q[i] - lo, kTwoPi) + kTwoPi, kTwoPi);
    }
    if (q[i] < lo || q[i] > hi) return false;
  }
  return true;
}

IkStats run_kdl(const std::vector<Isometry3>& targets,
                const std::vector<Configuration>& fallback_seeds, bool chain_seeds) {
  const SerialArm& arm = *wam();
  const KDL::Chain chain = kdl_chain(arm);
  Eigen::Matrix<double, 6, 1> L;
  L << 1, 1, 1, 0.1, 0.1, 0.1;
  KDL::ChainIkSolverPos_LMA solver(chain, L, 1e-4, 500);
  KDL::JntArray seed(chain.getNrOfJoints()), out(chain.getNrOfJoints());
  seed.data = fallback_seeds[0];
  IkStats s;
  for (std::size_t k = 1; k < targets.size(); ++k) {
    if (!chain_seeds) seed.data = fallback_seeds[k - 1];
    // KDL gets the full pose of the camera body frame (the chain ends there).
    const KDL::Frame goal = to_kdl(vantage::body_from_optical(targets[k]));
    const auto t0 = Clock::now();
    const int rc = solver.CartToJnt(seed, goal, out);
    const auto t1 = Clock::now();
    s.us.push_back(us_between(t0, t1));
    ++s.total;
    Configuration q = out.data;
    if (rc >= 0 && wrap_into_limits(arm, q)) {
      ++s.solved;
      seed.data = q;
    } else {
      seed.data = fallback_seeds[k - 1];
    }
  }
  return s;
}

double fk_ns() {
  const SerialArm& arm = *wam();
  const Walk& w = walk();
  std::vector<double> per_call;
  double sink = 0.0;
  for (int rep = 0; rep < 9; ++rep) {
    const auto t0 = Clock::now();
    for (int r = 0; r < 100; ++r) {
      for (const Configuration& q : w.q) sink += arm.camera_body_pose(q).translation().x();
    }
    const auto t1 = Clock::now();
    per_call.push_back(us_between(t0, t1) * 1e3 / (100.0 * static_cast<double>(w.q.size())));
  }
  benchmark::DoNotOptimize(sink);
  return median(per_call);
}

void print_summary() {
  const SerialArm& arm = *wam();
  const Walk& w = walk();
  const IkStats v = run_vantage(w.T_W_C, w.q, true);
  const IkStats kdl = run_kdl(w.T_W_C, w.q, true);
  // Far targets: independent random configurations' poses, seeded from the walk.
  std::mt19937_64 rng(7);
  std::vector<Isometry3> far_targets{w.T_W_C[0]};
  std::vector<Configuration> far_seeds{w.q[0]};
  for (int k = 0; k < kFarTargets; ++k) {
    far_targets.push_back(arm.camera_pose(arm.random_configuration(rng)));
    far_seeds.push_back(w.q[static_cast<std::size_t>(k + 1)]);
  }
  const IkStats vf = run_vantage(far_targets, far_seeds, false);
  const IkStats kf = run_kdl(far_targets, far_seeds, false);
  const auto rate = [](const IkStats& s) {
    return s.total > 0 ? static_cast<double>(s.solved) / s.total : 0.0;
  };
  const double v_us = median(v.us), k_us = median(kdl.us);
  std::printf("summary: fk_ns = %.1f\n", fk_ns());
  std::printf("summary: ik_solves = %d\n", v.total);
  std::printf("summary: ik_success_rate = %.4f\n", rate(v));
  std::printf("summary: ik_solve_us = %.2f\n", v_us);
  std::printf("summary: kdl_ik_success_rate = %.4f\n", rate(kdl));
  std::printf("summary: kdl_ik_solve_us = %.2f\n", k_us);
  std::printf("summary: kdl_over_vantage_ik_time_ratio = %.1f\n", v_us > 0.0 ? k_us / v_us : 0.0);
  std::printf("summary: ik_far_success_rate = %.4f\n", rate(vf));
  std::printf("summary: ik_far_solve_us = %.2f\n", median(vf.us));
  std::printf("summary: kdl_ik_far_success_rate = %.4f\n", rate(kf));
  std::printf("summary: kdl_ik_far_solve_us = %.2f\n", median(kf.us));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  (void)walk();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  return 0;
}
