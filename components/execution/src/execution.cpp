#include "vantage/execution/execution.hpp"

#include <algorithm>
#include <stdexcept>

namespace vantage::execution {

PlanFollower::PlanFollower(robot::RobotModelPtr robot, robot::Configuration start, double d_map_me)
    : robot_(std::move(robot)), q_(std::move(start)), d_map_me_(d_map_me) {
  if (!robot_) throw std::invalid_argument("execution: a robot model is required");
  if (!robot_->is_valid(q_)) {
    throw std::invalid_argument("execution: the start configuration is not valid for " +
                                robot_->name());
  }
  if (!(d_map_me_ > 0.0)) {
    throw std::invalid_argument("execution: timing.d_map_me must be > 0 meter-equivalents");
  }
}

bool PlanFollower::starts_here(const view_selection::Plan& plan) const {
  return plan.start.size() == q_.size() && robot_->distance(plan.start, q_) <= 1e-6;
}

void PlanFollower::restart(const robot::Configuration& q) {
  if (!robot_->is_valid(q))
    throw std::invalid_argument("execution: a restart configuration is not valid for " +
                                robot_->name());
  if (current_) {
    current_.reset();
    ++consumed_;
    ++dropped_;
  }
  q_ = q;
}

double PlanFollower::advance_current(double& budget) {
  const view_selection::Plan& plan = *current_;
  const double remaining = plan.length_me - progress_me_;
  robot::Configuration next;
  if (remaining <= budget) {
    next = plan.end;
    budget -= std::max(remaining, 0.0);
    current_.reset();
    ++consumed_;
  } else {
    progress_me_ += budget;
    budget = 0.0;
    next = robot_->interpolate(
        plan.start, plan.end,
        robot_->parameter_at(plan.start, plan.end, progress_me_ / plan.length_me));
  }
  const Isometry3 a = robot_->camera_body_pose(q_);
  const Isometry3 b = robot_->camera_body_pose(next);
  distance_m_ += (a.translation() - b.translation()).norm();
  const double step_me = robot_->distance(q_, next);
  distance_me_ += step_me;
  q_ = std::move(next);
  return step_me;
}

ExecutionComponent::ExecutionComponent(const ExecutionConfig& config, robot::RobotModelPtr robot,
                                       robot::Configuration start)
    : follower_(std::move(robot), std::move(start), config.d_map_me),
      command_lead_s_(config.command_lead_s) {
  if (!(command_lead_s_ >= 0.0))
    throw std::invalid_argument("execution: command_lead_s must be >= 0 seconds");
}

bool ExecutionComponent::step(runtime::Context& context) {
  bool hold = false;
  if (const auto o = override_input.read(); o.value != nullptr) {
    hold = o.value->hold;
    if (o.value->restart != restarts_) {
      restarts_ = o.value->restart;
      follower_.restart(o.value->configuration);
    }
  }
  if (!hold) {
    follower_.advance([this](view_selection::Plan& plan) { return plans.try_pop(plan); });
  }
  ++iterations_;
  RobotState s;
  s.held = hold;
  s.configuration = follower_.configuration();
  s.stamp_s = context.now_s() + command_lead_s_;
  s.plans_consumed = follower_.plans_consumed();
  s.idle = follower_.idle();
  s.distance_traveled_m = follower_.distance_traveled_m();
  s.distance_traveled_me = follower_.distance_traveled_me();
  s.iterations = iterations_;
  view_selection::PlanFeedback f;
  f.plans_finished = s.plans_consumed;
  f.idle = follower_.idle();
  f.stamp_s = s.stamp_s;
  f.configuration = s.configuration;
  f.restarts = restarts_;
  (void)feedback.try_push(std::move(f));
  (void)state.try_push(std::move(s));
  return true;
}

}  // namespace vantage::execution
