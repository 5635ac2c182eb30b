// Execution (paper §4, §8): pops plans from the plan queue (k = 2) and moves the robot so that the
// camera travels at most D_map meter-equivalents per mapping iteration; keeps the distance
// traveled in metres (camera translation) and in meter-equivalents (eq. 1).
//
// PlanFollower is the logic (no threads); ExecutionComponent is the runtime component that
// steps it once per mapping period and publishes the robot state.
// Thread safety: PlanFollower is used by one thread; the component by its executor's thread.
#pragma once

#include <cstdint>
#include <optional>

#include "vantage/robot/robot_model.hpp"
#include "vantage/runtime/component.hpp"
#include "vantage/view_selection/planner.hpp"

namespace vantage::execution {

// What execution tells the rest of the loop after each step.
struct RobotState {
  robot::Configuration configuration;  // where the robot is now
  double stamp_s =
      0.0;  // when the robot is there (virtual or real; ExecutionConfig::command_lead_s)
  std::uint64_t plans_consumed = 0;  // plans finished so far (feedback for the plan queue)
  bool idle = true;                  // no plan in progress and none queued
  double distance_traveled_m = 0.0;
  double distance_traveled_me = 0.0;
  std::uint64_t iterations = 0;  // execution steps so far
  bool held = false;             // the step was held (ExecutionOverride::hold)
};

// What the robot's side tells execution (vantage_controller's robot link): hold the command
// (stale sensor data, a stalled component), and restart from where the robot was measured to be.
struct ExecutionOverride {
  bool hold = false;  // while set, the command does not move
  // A new value: drop every plan and continue from `configuration` (the robot's measured one).
  std::uint64_t restart = 0;
  robot::Configuration configuration;
};

class PlanFollower {
 public:
  // d_map_me: the most the camera may move per step (> 0). Throws std::invalid_argument for an
  // invalid start configuration or step.
  PlanFollower(robot::RobotModelPtr robot, robot::Configuration start, double d_map_me);

  // Moves along the plans by at most d_map_me; when the current plan ends, `next_plan(plan)` is
  // asked for the next one (returns false when none is queued). Plans start where the previous
  // one ends; one that starts farther than 1e-6 me from the command (planned before a restart)
  // is dropped and counted as consumed. Returns the distance moved (me).
  template <class NextPlan>
  double advance(NextPlan&& next_plan) {
    double budget = d_map_me_;
    double moved = 0.0;
    while (budget > 0.0) {
      if (!current_) {
        if (!next_plan(next_)) break;
        if (!starts_here(next_)) {
          ++consumed_;
          ++dropped_;
          continue;
        }
        current_ = std::move(next_);
        progress_me_ = 0.0;
      }
      moved += advance_current(budget);
    }
    return moved;
  }
  // Drops the plan in progress (counted as consumed) and continues from q (valid for the robot).
  void restart(const robot::Configuration& q);

  const robot::Configuration& configuration() const { return q_; }
  // True when no plan is in progress.
  bool idle() const { return !current_.has_value(); }
  std::uint64_t plans_consumed() const { return consumed_; }
  double distance_traveled_m() const { return distance_m_; }
  double distance_traveled_me() const { return distance_me_; }
  // Plans dropped at a restart or because they started elsewhere.
  std::uint64_t plans_dropped() const { return dropped_; }

 private:
  bool starts_here(const view_selection::Plan& plan) const;
  robot::RobotModelPtr robot_;
  robot::Configuration q_;
  double d_map_me_;
  // Moves along current_ by at most `budget` (reduced by what was used).
  double advance_current(double& budget);

  std::optional<view_selection::Plan> current_;
  view_selection::Plan next_;  // reused: popping a plan allocates nothing once sized
  double progress_me_ = 0.0;   // along current_
  std::uint64_t consumed_ = 0;
  std::uint64_t dropped_ = 0;
  double distance_m_ = 0.0;
  double distance_me_ = 0.0;
};

struct ExecutionConfig {
  double d_map_me = 0.02;  // D_map: camera motion per mapping iteration, meter-equivalents
  // When the robot reaches a step's command after the step, s: states and feedback are stamped
  // with that time, so that view selection waits for a frame from there before it calls the
  // robot settled. 0: at once (the in-process loop's camera renders the command);
  // vantage_controller: T_map (its trajectories reach the command a period later).
  double command_lead_s = 0.0;
};

// Ports: "plans" (queue input, the plan queue: connect with capacity k, reject policy),
// "override" (optional latest input: hold and restart from the robot link), "state" (RobotState
// output, for the camera and view selection), "feedback". Step it periodically with the mapping
// period T_map.
class ExecutionComponent final : public runtime::Component {
 public:
  ExecutionComponent(const ExecutionConfig& config, robot::RobotModelPtr robot,
                     robot::Configuration start);
  bool step(runtime::Context& context) override;

  runtime::InputPort<view_selection::Plan>& plans = add_input<view_selection::Plan>("plans");
  runtime::InputPort<ExecutionOverride>& override_input =
      add_latest_input<ExecutionOverride>("override", runtime::kOptional);
  runtime::OutputPort<RobotState>& state = add_output<RobotState>("state");
  runtime::OutputPort<view_selection::PlanFeedback>& feedback =
      add_output<view_selection::PlanFeedback>("feedback");

  const PlanFollower& follower() const { return follower_; }

 private:
  PlanFollower follower_;
  double command_lead_s_;
  std::uint64_t iterations_ = 0;
  std::uint64_t restarts_ = 0;
};

}  // namespace vantage::execution
