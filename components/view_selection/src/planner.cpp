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

bool InterpolationPlanner::is_collision_free(const sim::RobotModel& robot, const MapQueries& map,
                                             const sim::Configuration& q,
                                             std::vector<sim::CollisionSphere>& scratch) {
  robot.collision_spheres(q, scratch);
  for (const sim::CollisionSphere& s : scratch) {
    if (!map.is_ball_free(s.center_W, s.radius_m)) return false;
  }
  return true;
}

PlanResult InterpolationPlanner::plan(const PlanRequest& request, const sim::RobotModel& robot,
                                      const MapQueries& map) const {
  PlanResult result;
  if (!robot.is_valid(request.start) || !robot.is_valid(request.goal) ||
      !(request.max_length_me > 0.0)) {
    return result;
  }
  const double total = robot.distance(request.start, request.goal);
  const double length = std::min(total, request.max_length_me);
  const double t_end = total > 0.0 ? length / total : 1.0;
  const double checked = request.check_to_goal ? total : length;
  // Steps of at most one voxel in meter-equivalents (translation dominates the free-flyer's
  // sweep; a rotation of 0.5 * angle also bounds how far an arm's links move).
  const int steps = std::max(1, static_cast<int>(std::ceil(checked / map.voxel_size_m())));
  std::vector<sim::CollisionSphere> scratch;
  const double t_checked = total > 0.0 ? checked / total : 1.0;
  for (int s = 1; s <= steps; ++s) {
    const sim::Configuration q =
        robot.interpolate(request.start, request.goal, t_checked * s / steps);
    if (!robot.within_bounds(q)) {
      result.status = PlanStatus::kOutOfBounds;
      return result;
    }
    ++result.collision_checks;
    if (!is_collision_free(robot, map, q, scratch)) {
      result.status = PlanStatus::kInCollision;
      return result;
    }
  }
  result.status = PlanStatus::kSuccess;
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
