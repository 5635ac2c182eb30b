// The interpolation planner (paper §5): lerp of translation + slerp of rotation for the
// free-flyer, joint-space lerp for an arm (whatever RobotModel::interpolate does), truncated to
// D_planmax meter-equivalents and collision-checked at a step no larger than the voxel size.
// Failure is a value naming the check that failed (OMPL's PlannerStatus style), never an
// exception. Thread safety: stateless; call from any thread with a const map.
#pragma once

#include <cstdint>
#include <string_view>

#include "vantage/robot/robot_model.hpp"
#include "vantage/view_selection/map_queries.hpp"

namespace vantage::view_selection {

struct Plan {
  robot::Configuration start;
  robot::Configuration end;   // the truncated end (== goal when reaches_goal)
  robot::Configuration goal;  // the pose the plan heads for
  double length_me = 0.0;     // robot.path_length(start, end): the camera's path, meter-equiv.
  bool reaches_goal = false;  // end == goal
};

// What execution reports back to view selection after each of its steps: how many plans it has
// finished (so the planner knows how many of the k queue slots are taken) and where the robot is.
struct PlanFeedback {
  std::uint64_t plans_finished = 0;  // finished or dropped
  bool idle = true;                  // no plan in progress
  double stamp_s = 0.0;
  robot::Configuration configuration;
  // Times execution dropped its plans and restarted from where the robot was measured to be (a
  // robot that moved while held, or restarted elsewhere): plans then start at `configuration`.
  std::uint64_t restarts = 0;
};

enum class PlanStatus {
  kSuccess,
  kInvalidConfiguration,  // start or goal not a valid configuration
  kOutOfBounds,           // a configuration on the path violates static reachability
  kInCollision,           // a configuration on the path hits seen or unseen space
};
std::string_view to_string(PlanStatus status);

struct PlanRequest {
  const robot::Configuration& start;
  const robot::Configuration& goal;
  double max_length_me;  // D_planmax; the plan stops after this much motion
  // How much of the straight path is collision-checked: the whole way to the goal (a new
  // target) or only the truncated part (extending a plan toward a target already checked).
  bool check_to_goal = true;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidConfiguration;
  Plan plan;
  int collision_checks = 0;
};

class InterpolationPlanner {
 public:
  PlanResult plan(const PlanRequest& request, const robot::RobotModel& robot,
                  const MapQueries& map) const;

  // True when the robot at q is free of self-collision and collision-free in the map (every
  // collision sphere known free, the fixed ones of a mounted base aside).
  static bool is_collision_free(const robot::RobotModel& robot, const MapQueries& map,
                                const robot::Configuration& q,
                                std::vector<robot::CollisionSphere>& scratch);
  // Checks the configurations robot.interpolate(a, b, t) for t in (0, t_max], at the steps
  // robot.motion_check_steps asks for: bounds, then collision (self-collision first). Adds the
  // number of configurations checked to `checks`.
  static PlanStatus check_motion(const robot::RobotModel& robot, const MapQueries& map,
                                 const robot::Configuration& a, const robot::Configuration& b,
                                 double t_max, std::vector<robot::CollisionSphere>& scratch,
                                 int& checks);
};

}  // namespace vantage::view_selection
