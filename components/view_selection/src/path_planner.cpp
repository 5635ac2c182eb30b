#include "vantage/view_selection/path_planner.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>

#include "vantage/view_selection/joint_space_path_planner.hpp"
#include "vantage/view_selection/planner.hpp"

namespace vantage::view_selection {

namespace {

// Lattice offsets from the origin, 21 bits each (±2^20 cells: ±100 km at 0.1 m).
constexpr std::int64_t kBias = std::int64_t{1} << 20;
std::uint64_t key_of(std::int64_t i, std::int64_t j, std::int64_t k) {
  return (static_cast<std::uint64_t>(i + kBias) << 42) |
         (static_cast<std::uint64_t>(j + kBias) << 21) | static_cast<std::uint64_t>(k + kBias);
}
Eigen::Vector3i offsets_of(std::uint64_t key) {
  constexpr std::uint64_t mask = (std::uint64_t{1} << 21) - 1;
  return {static_cast<int>(static_cast<std::int64_t>((key >> 42) & mask) - kBias),
          static_cast<int>(static_cast<std::int64_t>((key >> 21) & mask) - kBias),
          static_cast<int>(static_cast<std::int64_t>(key & mask) - kBias)};
}

// A configuration with the camera at p_W, oriented like `like` (the lattice does not care about
// orientation; the legs are re-oriented after shortcutting).
std::optional<robot::Configuration> configuration_at(const robot::RobotModel& robot,
                                                     const Vec3& p_W,
                                                     const robot::Configuration& like) {
  Isometry3 T_W_C = robot.camera_pose(like);
  T_W_C.translation() = p_W;
  return robot.configuration_for_camera_pose(T_W_C, like);
}

}  // namespace

std::string_view to_string(PathStatus status) {
  switch (status) {
    case PathStatus::kFound:
      return "found";
    case PathStatus::kInvalidEndpoint:
      return "invalid endpoint";
    case PathStatus::kNoPath:
      return "no path";
    case PathStatus::kGaveUp:
      return "gave up";
  }
  return "unknown";
}

void PathPlannerConfig::read(YamlReader& r) {
  r.read("enabled", enabled);
  std::string name = method == PathPlannerMethod::kRrtConnect ? "rrt_connect" : "lattice";
  r.read_choice("method", name, {"lattice", "rrt_connect"});
  method = name == "rrt_connect" ? PathPlannerMethod::kRrtConnect : PathPlannerMethod::kLattice;
  r.read("rrt_max_iterations", rrt_max_iterations, Range{1, 10000000});
  r.read("rrt_max_time_s", rrt_max_time_s, Range::non_negative());
  r.read("rrt_range", rrt_range, Range::positive());
  r.read("rrt_check_step", rrt_check_step, Range::positive());
  r.read("cell_m", cell_m, Range::positive());
  r.read("max_expanded_nodes", max_expanded_nodes, Range{1, 10000000});
  r.read("heuristic_weight", heuristic_weight, Range{1.0, 100.0});
  r.finish();
}

void PathPlannerConfig::validate() const {
  if (!(cell_m > 0.0)) {
    throw std::invalid_argument(
        "view_selection.path_planner.cell_m: expected a positive size in m");
  }
  if (!(heuristic_weight >= 1.0)) {
    throw std::invalid_argument(
        "view_selection.path_planner.heuristic_weight: expected a weight >= 1");
  }
  if (max_expanded_nodes < 1) {
    throw std::invalid_argument(
        "view_selection.path_planner.max_expanded_nodes: expected an integer >= 1");
  }
  if (rrt_max_iterations < 1) {
    throw std::invalid_argument(
        "view_selection.path_planner.rrt_max_iterations: expected an integer >= 1");
  }
  if (!(rrt_max_time_s >= 0.0) || !std::isfinite(rrt_max_time_s)) {
    throw std::invalid_argument(
        "view_selection.path_planner.rrt_max_time_s: expected a time >= 0 s (0: no clock)");
  }
  if (!(rrt_range > 0.0) || !(rrt_check_step > 0.0)) {
    throw std::invalid_argument(
        "view_selection.path_planner.rrt_range, rrt_check_step: expected positive lengths");
  }
}

std::unique_ptr<PathPlanner> make_path_planner(const PathPlannerConfig& config) {
  if (config.method == PathPlannerMethod::kRrtConnect) {
    return std::make_unique<JointSpacePathPlanner>(config);
  }
  return std::make_unique<LatticePathPlanner>(config);
}

LatticePathPlanner::LatticePathPlanner(PathPlannerConfig config) : config_(config) {
  config_.validate();
}

bool LatticePathPlanner::proven_unreachable(const robot::Configuration& start,
                                            const robot::RobotModel& robot,
                                            const Vec3& goal_W) const {
  if (component_.empty() || robot.camera_pose(start).translation() != origin_W_) return false;
  const double cell = config_.cell_m;
  const double connect_m = connect_distance_m();
  const Vec3 g = (goal_W - origin_W_) / cell;
  const int reach = static_cast<int>(std::ceil(connect_m / cell));
  const Eigen::Vector3i c(static_cast<int>(std::lround(g.x())),
                          static_cast<int>(std::lround(g.y())),
                          static_cast<int>(std::lround(g.z())));
  for (int dz = -reach; dz <= reach; ++dz) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const Eigen::Vector3i o = c + Eigen::Vector3i(dx, dy, dz);
        if ((origin_W_ + cell * o.cast<double>() - goal_W).norm() > connect_m) continue;
        if (component_.count(key_of(o.x(), o.y(), o.z())) != 0) return false;
      }
    }
  }
  return true;
}

bool LatticePathPlanner::valid(std::uint64_t key, const Vec3& p_W, const robot::RobotModel& robot,
                               const MapQueries& map, const robot::Configuration& orientation_of) {
  const auto it = validity_.find(key);
  if (it != validity_.end()) return it->second;
  const auto q = configuration_at(robot, p_W, orientation_of);
  const bool ok = q && robot.within_bounds(*q) &&
                  InterpolationPlanner::is_collision_free(robot, map, *q, spheres_);
  validity_.emplace(key, ok);
  return ok;
}

PathResult LatticePathPlanner::plan(const robot::Configuration& start,
                                    const robot::Configuration& goal,
                                    const robot::RobotModel& robot, const MapQueries& map) {
  PathResult result;
  if (!robot.is_valid(start) || !robot.is_valid(goal) || !robot.within_bounds(goal) ||
      !InterpolationPlanner::is_collision_free(robot, map, goal, spheres_)) {
    return result;
  }
  const Vec3 start_W = robot.camera_pose(start).translation();
  const Vec3 goal_W = robot.camera_pose(goal).translation();
  if (start_W != origin_W_) {
    validity_.clear();
    component_.clear();
    origin_W_ = start_W;
  }
  if (proven_unreachable(start, robot, goal_W)) {
    result.status = PathStatus::kNoPath;
    return result;
  }
  const double cell = config_.cell_m;
  auto position = [&](std::uint64_t key) -> Vec3 {
    return origin_W_ + cell * offsets_of(key).cast<double>();
  };
  const double connect_m = connect_distance_m();
  int checks = 0;
  auto leg_free = [&](const robot::Configuration& a, const robot::Configuration& b) {
    return InterpolationPlanner::check_motion(robot, map, a, b, 1.0, spheres_, checks) ==
           PlanStatus::kSuccess;
  };

  nodes_.clear();
  using Entry = std::pair<double, std::uint64_t>;  // (f, key)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const std::uint64_t start_key = key_of(0, 0, 0);
  validity_[start_key] = true;  // the robot is there
  nodes_[start_key] = Node{0.0, start_key, false};
  const double w = config_.heuristic_weight;
  open.emplace(w * (goal_W - start_W).norm(), start_key);
  std::uint64_t reached = 0;
  bool found = false;
  while (!open.empty()) {
    const auto [f, key] = open.top();
    open.pop();
    const auto node_it = nodes_.find(key);
    if (node_it == nodes_.end()) continue;  // its edge was blocked
    Node& node = node_it->second;
    // Closed, or a stale entry of a node since reached more cheaply.
    if (node.closed || f > node.g + w * (goal_W - position(key)).norm() + 1e-12) continue;
    const Vec3 p = position(key);
    // Lazy edge check (the valid end balls miss a sliver of the edge's sweep): exactly, as the
    // interpolation planner checks a path, and only for edges that A* wants to use.
    if (key != start_key) {
      const Vec3 parent_p = position(node.parent);
      const auto qa = node.parent == start_key ? std::optional(start)
                                               : configuration_at(robot, parent_p, start);
      const auto qb = configuration_at(robot, p, start);
      if (!qa || !qb || !leg_free(*qa, *qb)) {
        nodes_.erase(key);  // another parent may still reach it
        continue;
      }
    }
    node.closed = true;
    if (++result.expanded_nodes > config_.max_expanded_nodes) {
      result.status = PathStatus::kGaveUp;
      return result;
    }
    if ((p - goal_W).norm() <= connect_m) {
      const auto q = key == start_key ? std::optional(start) : configuration_at(robot, p, start);
      if (q && leg_free(*q, goal)) {
        reached = key;
        found = true;
        break;
      }
    }
    const double g = node.g;
    const Eigen::Vector3i o = offsets_of(key);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const std::uint64_t nk = key_of(o.x() + dx, o.y() + dy, o.z() + dz);
          const Vec3 np = position(nk);
          const double ng = g + cell * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          const auto it = nodes_.find(nk);
          if (it != nodes_.end() && (it->second.closed || it->second.g <= ng)) continue;
          if (!valid(nk, np, robot, map, start)) continue;
          nodes_[nk] = Node{ng, key, false};
          open.emplace(ng + w * (goal_W - np).norm(), nk);
        }
      }
    }
  }
  if (!found) {
    // The open list ran dry: every node reachable from the start is closed.
    component_.clear();
    for (const auto& [key, node] : nodes_) {
      if (node.closed) component_.insert(key);
    }
    result.status = PathStatus::kNoPath;
    return result;
  }

  // Lattice positions from start to goal.
  std::vector<Vec3> points{goal_W};
  for (std::uint64_t k = reached; k != start_key; k = nodes_[k].parent)
    points.push_back(position(k));
  points.push_back(start_W);
  std::reverse(points.begin(), points.end());
  // Arc-length fractions for the orientation of each point.
  std::vector<double> s(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i)
    s[i] = s[i - 1] + (points[i] - points[i - 1]).norm();
  const Isometry3 T_start = robot.camera_pose(start);
  const Isometry3 T_goal = robot.camera_pose(goal);
  const Eigen::Quaterniond r0(T_start.linear()), r1(T_goal.linear());
  auto configuration_of = [&](std::size_t i) -> std::optional<robot::Configuration> {
    if (i == 0) return start;
    if (i + 1 == points.size()) return goal;
    Isometry3 T = Isometry3::Identity();
    T.linear() = r0.slerp(s.back() > 0 ? s[i] / s.back() : 1.0, r1).toRotationMatrix();
    T.translation() = points[i];
    return robot.configuration_for_camera_pose(T, start);
  };
  // Greedy shortcutting: from each kept point, the farthest later point with a free leg; each
  // kept leg is checked exactly (orientation included), so the path is one the interpolation
  // planner accepts leg by leg.
  std::size_t i = 0;
  robot::Configuration from = start;
  while (i + 1 < points.size()) {
    std::size_t next = i + 1;
    std::optional<robot::Configuration> next_q = configuration_of(next);
    if (!next_q || !leg_free(from, *next_q)) {
      result.status = PathStatus::kNoPath;  // the coarse lattice edge was not free after all
      result.waypoints.clear();
      return result;
    }
    for (std::size_t j = next + 1; j < points.size(); ++j) {
      const auto q = configuration_of(j);
      if (!q || !leg_free(from, *q)) break;
      next = j;
      next_q = q;
    }
    result.length_me += robot.distance(from, *next_q);
    result.waypoints.push_back(*next_q);
    from = *next_q;
    i = next;
  }
  result.status = PathStatus::kFound;
  return result;
}

}  // namespace vantage::view_selection
