#include "vantage/view_selection/joint_space_path_planner.hpp"

#include <chrono>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/Planner.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "vantage/view_selection/planner.hpp"

namespace vantage::view_selection {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using robot::Configuration;

Configuration to_configuration(const ob::State* s, int n) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const Eigen::VectorXd>(v, n);
}

void to_state(const Configuration& q, ob::State* s) {
  double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  for (Eigen::Index i = 0; i < q.size(); ++i) v[i] = q[i];
}

// Uniform samples from the robot model's own bounds (RobotModel::random_configuration), from a
// generator the planner seeds, so that planning does not depend on OMPL's process-wide seed.
class ModelSampler final : public ob::StateSampler {
 public:
  ModelSampler(const ob::StateSpace* space, const robot::RobotModel& robot, std::uint64_t seed)
      : ob::StateSampler(space), robot_(robot), rng_(seed) {}
  void sampleUniform(ob::State* state) override {
    to_state(robot_.random_configuration(rng_), state);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const int n = robot_.configuration_size();
    Configuration q = to_configuration(near, n);
    std::uniform_real_distribution<double> u(-distance, distance);
    for (int i = 0; i < n; ++i) q[i] += u(rng_);
    to_state(q, state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    const int n = robot_.configuration_size();
    Configuration q = to_configuration(mean, n);
    std::normal_distribution<double> g(0.0, stddev);
    for (int i = 0; i < n; ++i) q[i] += g(rng_);
    to_state(q, state);
  }

 private:
  const robot::RobotModel& robot_;
  std::mt19937_64 rng_;
};

// Tree edges: the states at most `step` apart (largest coordinate change) along the straight
// line, each checked by the space information's validity checker.
class CoarseMotionValidator final : public ob::MotionValidator {
 public:
  CoarseMotionValidator(const ob::SpaceInformationPtr& si, int n, double step)
      : ob::MotionValidator(si), n_(n), step_(step) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Configuration a = to_configuration(s1, n_), b = to_configuration(s2, n_);
    const int steps =
        std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / step_)));
    ob::State* s = si_->allocState();
    bool ok = true;
    for (int k = 1; k <= steps && ok; ++k) {
      to_state(a + (b - a) * (static_cast<double>(k) / steps), s);
      ok = si_->isValid(s);
      ok ? ++valid_ : ++invalid_;
    }
    si_->freeState(s);
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    // RRT-Connect uses the plain check; this form reports no partial progress.
    last_valid.second = 0.0;
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
    return checkMotion(s1, s2);
  }

 private:
  int n_;
  double step_;
};

std::uint64_t seed_of(const Configuration& a, const Configuration& b) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  auto mix = [&h](double x) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    h ^= bits + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  };
  for (Eigen::Index i = 0; i < a.size(); ++i) mix(a[i]);
  for (Eigen::Index i = 0; i < b.size(); ++i) mix(b[i]);
  return h;
}

}  // namespace

JointSpacePathPlanner::JointSpacePathPlanner(PathPlannerConfig config) : config_(config) {
  config_.validate();
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // no per-plan console lines
}

PathResult JointSpacePathPlanner::plan(const Configuration& start, const Configuration& goal,
                                       const robot::RobotModel& robot, const MapQueries& map) {
  PathResult result;
  const int n = robot.configuration_size();
  auto state_free = [&](const Configuration& q) {
    return robot.within_bounds(q) &&
           InterpolationPlanner::is_collision_free(robot, map, q, spheres_);
  };
  if (!robot.is_valid(start) || !robot.is_valid(goal) || !state_free(start) || !state_free(goal)) {
    return result;
  }

  // The space's own bounds only bound the coordinates; the model's bounds are in the sampler
  // and the validity checker.
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (int i = 0; i < n; ++i) {
    const double reach = std::max({std::abs(start[i]), std::abs(goal[i]), 1.0}) * 10.0;
    bounds.setLow(i, -reach);
    bounds.setHigh(i, reach);
  }
  space->setBounds(bounds);
  const std::uint64_t seed = seed_of(start, goal);
  space->setStateSamplerAllocator([&robot, seed](const ob::StateSpace* s) {
    return std::make_shared<ModelSampler>(s, robot, seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [&](const ob::State* s) { return state_free(to_configuration(s, n)); });
  si->setMotionValidator(std::make_shared<CoarseMotionValidator>(si, n, config_.rrt_check_step));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s0(space), s1(space);
  to_state(start, s0.get());
  to_state(goal, s1.get());
  pdef->setStartAndGoalStates(s0, s1);
  auto rrt = std::make_shared<og::RRTConnect>(si);
  rrt->setProblemDefinition(pdef);
  rrt->setRange(config_.rrt_range);
  rrt->setNearestNeighbors<ompl::NearestNeighborsLinear>();  // also sets the planner up
  int iterations = 0;
  const int max_iterations = config_.rrt_max_iterations;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(config_.rrt_max_time_s));
  const bool clocked = config_.rrt_max_time_s > 0.0;
  const ob::PlannerTerminationCondition ptc([&] {
    return ++iterations > max_iterations ||
           (clocked && std::chrono::steady_clock::now() >= deadline);
  });
  const ob::PlannerStatus status = rrt->solve(ptc);
  result.expanded_nodes = std::min(iterations, max_iterations);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.status = PathStatus::kGaveUp;
    return result;
  }
  const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Configuration> points;
  points.reserve(path->getStateCount());
  for (std::size_t i = 0; i < path->getStateCount(); ++i) {
    points.push_back(to_configuration(path->getState(i), n));
  }
  points.front() = start;
  points.back() = goal;

  // Greedy shortcutting with the exact check: from each kept point, the farthest later point
  // with a free leg.
  int checks = 0;
  auto leg_free = [&](const Configuration& a, const Configuration& b) {
    return InterpolationPlanner::check_motion(robot, map, a, b, 1.0, spheres_, checks) ==
           PlanStatus::kSuccess;
  };
  std::size_t i = 0;
  while (i + 1 < points.size()) {
    std::size_t next = 0;
    for (std::size_t j = points.size() - 1; j > i; --j) {
      if (leg_free(points[i], points[j])) {
        next = j;
        break;
      }
    }
    if (next == 0) {
      // A tree edge that the coarse check passed but the exact one does not.
      result.status = PathStatus::kNoPath;
      result.waypoints.clear();
      result.length_me = 0.0;
      return result;
    }
    result.length_me += robot.path_length(points[i], points[next]);
    result.waypoints.push_back(points[next]);
    i = next;
  }
  result.status = PathStatus::kFound;
  return result;
}

}  // namespace vantage::view_selection
