#include "vantage/view_selection/planner.hpp"

#include <algorithm>
#include <cmath>

namespace vantage::view_selection {

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kInvalidConfiguration:
      return "invalid configuration";
    case PlanStatus::kOutOfBounds:
      return "out of bounds";
    case PlanStatus::kInCollision:
      return "in collision";
  }
  return "unknown";
}

bool InterpolationPlanner::is_collision_free(const robot::RobotModel& robot, const MapQueries& map,
                                             const robot::Configuration& q,
                                             std::vector<robot::CollisionSphere>& scratch) {
  if (robot.in_self_collision(q)) return false;
  robot.collision_spheres(q, scratch);
  for (std::size_t i = robot.fixed_sphere_count(); i < scratch.size(); ++i) {
    if (!map.is_ball_free(scratch[i].center_W, scratch[i].radius_m)) return false;
  }
  return true;
}

PlanStatus InterpolationPlanner::check_motion(const robot::RobotModel& robot, const MapQueries& map,
                                              const robot::Configuration& a,
                                              const robot::Configuration& b, double t_max,
                                              std::vector<robot::CollisionSphere>& scratch,
                                              int& checks) {
  // The model bounds how far its collision geometry moves between checks (the free-flyer: one
  // voxel of camera motion; an arm: a fraction of a voxel for every link point).
  const int steps = robot.motion_check_steps(a, b, t_max, map.voxel_size_m());
  for (int s = 1; s <= steps; ++s) {
    const robot::Configuration q = robot.interpolate(a, b, t_max * s / steps);
    if (!robot.within_bounds(q)) return PlanStatus::kOutOfBounds;
    ++checks;
    if (!is_collision_free(robot, map, q, scratch)) return PlanStatus::kInCollision;
  }
  return PlanStatus::kSuccess;
}

PlanResult InterpolationPlanner::plan(const PlanRequest& request, const robot::RobotModel& robot,
                                      const MapQueries& map) const {
  PlanResult result;
  if (!robot.is_valid(request.start) || !robot.is_valid(request.goal) ||
      !(request.max_length_me > 0.0)) {
    return result;
  }
  // D_planmax is measured along the camera's path (the same as eq. 1 for lerp + slerp).
  const double total = robot.path_length(request.start, request.goal);
  const double length = std::min(total, request.max_length_me);
  const double t_end =
      total > 0.0 ? robot.parameter_at(request.start, request.goal, length / total) : 1.0;
  const double t_checked = request.check_to_goal ? 1.0 : t_end;
  std::vector<robot::CollisionSphere> scratch;
  result.status = check_motion(robot, map, request.start, request.goal, t_checked, scratch,
                               result.collision_checks);
  if (result.status != PlanStatus::kSuccess) return result;
  result.plan.start = request.start;
  result.plan.goal = request.goal;
  result.plan.reaches_goal = length >= total;
  result.plan.end = result.plan.reaches_goal
                        ? request.goal
                        : robot.interpolate(request.start, request.goal, t_end);
  result.plan.length_me = length;
  return result;
}

}  // namespace vantage::view_selection
