// The configuration-space path planner for arms (paper §7.1: "a PRM once we move to higher
// dimensions"): OMPL's RRT-Connect over the robot's configuration vector where the straight
// joint-space interpolation is blocked. States are valid when within the model's bounds, free
// of self-collision and collision-free in the map (unseen space counts as occupied, as for
// InterpolationPlanner); tree edges are checked at config.rrt_check_step in configuration space.
// The tree's path is shortcut greedily and every kept leg is checked exactly as
// InterpolationPlanner checks a plan (robot.motion_check_steps), so the result is a path the
// interpolation planner accepts leg by leg.
//
// Replays: sampling uses a generator seeded from the start and goal, nearest neighbours are
// searched linearly, and the planner stops after config.rrt_max_iterations iterations rather
// than after a wall-clock time, so the same inputs always give the same path.
//
// Failure is a value (PathStatus::kInvalidEndpoint, kGaveUp), never an exception. Thread
// safety: one thread uses a planner object; OMPL runs on the calling thread.
#pragma once

#include <vector>

#include "vantage/view_selection/path_planner.hpp"

namespace vantage::view_selection {

class JointSpacePathPlanner final : public PathPlanner {
 public:
  // Throws std::invalid_argument for a bad config.
  explicit JointSpacePathPlanner(PathPlannerConfig config = {});

  void forget_map() override {}
  PathResult plan(const robot::Configuration& start, const robot::Configuration& goal,
                  const robot::RobotModel& robot, const MapQueries& map) override;

  const PathPlannerConfig& config() const { return config_; }

 private:
  PathPlannerConfig config_;
  std::vector<robot::CollisionSphere> spheres_;
};

}  // namespace vantage::view_selection
