// The lattice path planner: the fallback when the straight interpolation path to a viewing pose
// is blocked (a target under a table, behind an object, around a corner). A* over a lattice of
// camera positions (weighted A*, edge cell_m, anchored at the start so that the start is a node),
// 26-connected, a node valid when the robot placed there is within bounds and collision-free in the
// map (unseen space counts as occupied, as for InterpolationPlanner); an edge joins two valid
// nodes. The lattice path is shortcut greedily and every remaining straight segment is checked
// exactly as InterpolationPlanner checks a path (steps of at most one voxel), so what it returns is
// a path the interpolation planner accepts leg by leg. Orientation is slerped from start to goal
// along the path's length.
//
// The lattice only makes sense where the camera position determines the robot's collision
// geometry (the free-flyer); for other robots it is still correct (every leg is checked on the
// robot's own collision model) but may fail where joint-space planning would succeed.
//
// Failure is a value (PathStatus), never an exception. Thread safety: a planner object keeps a
// per-map cache of node validity; one thread uses it. Call forget_map() whenever the map changes.
// Arms use JointSpacePathPlanner (joint_space_path_planner.hpp) behind the same interface.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "vantage/common/yaml_reader.hpp"
#include "vantage/robot/robot_model.hpp"
#include "vantage/view_selection/map_queries.hpp"

namespace vantage::view_selection {

// Which path planner backs up the straight interpolation path.
enum class PathPlannerMethod {
  kLattice,     // A* over camera positions (LatticePathPlanner): the free-flyer
  kRrtConnect,  // OMPL's RRT-Connect in configuration space (JointSpacePathPlanner): arms
};

struct PathPlannerConfig {
  bool enabled = true;
  PathPlannerMethod method = PathPlannerMethod::kLattice;
  double cell_m = 0.1;            // lattice spacing, metres
  int max_expanded_nodes = 3000;  // A* gives up after expanding this many nodes
  // Weighted A* (f = g + w h): w > 1 expands far fewer nodes round large obstacles, for paths
  // at most w times the lattice optimum (shortcutting straightens them again).
  double heuristic_weight = 2.0;
  // rrt_connect: RRT-Connect iterations before it gives up (an iteration count, not a clock, so a
  // replay with the same seed plans the same paths), its extension range in configuration-space
  // units (rad for a revolute arm), and the configuration-space step of its own validity checks
  // between tree nodes (every kept leg is then checked exactly, like a straight plan).
  int rrt_max_iterations = 1500;
  // rrt_connect: also gives up after this much wall time (s) when > 0, so that one search cannot
  // hold the update past its goal on a slow machine. 0: the iteration count alone (replays are
  // bit-identical only then, or while no search reaches the clock).
  double rrt_max_time_s = 0.0;
  double rrt_range = 0.6;
  double rrt_check_step = 0.05;
  // Reads `view_selection.path_planner.*`; throws ConfigError for bad keys or values.
  void read(YamlReader& reader);
  // Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

enum class PathStatus {
  kFound,
  kInvalidEndpoint,  // start or goal not valid, out of bounds or in collision
  kNoPath,           // the reachable lattice holds no path (explored completely)
  kGaveUp,           // max_expanded_nodes reached
};
std::string_view to_string(PathStatus status);

struct PathResult {
  PathStatus status = PathStatus::kInvalidEndpoint;
  // The configurations to pass through after the start, the goal last (only when kFound).
  std::vector<robot::Configuration> waypoints;
  double length_me = 0.0;  // sum of robot.distance over the legs
  int expanded_nodes = 0;
};

// A planner of collision-free paths from a start to a goal configuration, used where the
// straight interpolation is blocked. Every leg of a returned path passes
// InterpolationPlanner::check_motion. One thread uses a planner object.
class PathPlanner {
 public:
  virtual ~PathPlanner() = default;
  // Drops whatever the planner cached about the map (the map changed).
  virtual void forget_map() = 0;
  virtual PathResult plan(const robot::Configuration& start, const robot::Configuration& goal,
                          const robot::RobotModel& robot, const MapQueries& map) = 0;
};

// The planner that config.method names. Throws std::invalid_argument for a bad config.
std::unique_ptr<PathPlanner> make_path_planner(const PathPlannerConfig& config);

class LatticePathPlanner final : public PathPlanner {
 public:
  explicit LatticePathPlanner(PathPlannerConfig config = {});

  // Drops the cached node validity and the known start component (the map changed).
  void forget_map() override {
    validity_.clear();
    component_.clear();
  }

  PathResult plan(const robot::Configuration& start, const robot::Configuration& goal,
                  const robot::RobotModel& robot, const MapQueries& map) override;

  // True when a plan from `start` to a goal with camera position goal_W ends in kNoPath: an
  // earlier search from the same start on the same map (since forget_map()) closed every node it
  // could reach (the start's lattice component, up to the rare node whose only tried edge failed
  // its lazy check) without reaching its goal, and no node of that component lies within the
  // goal-connection distance of goal_W. False when nothing is known. plan()
  // answers such goals at once (still kNoPath, with no node expanded): the goals of one target
  // usually share a pocket, and each would otherwise explore the same component again.
  // Cost: up to 125 hash lookups.
  bool proven_unreachable(const robot::Configuration& start, const robot::RobotModel& robot,
                          const Vec3& goal_W) const;

  const PathPlannerConfig& config() const { return config_; }

 private:
  struct Node {
    double g = 0.0;
    std::uint64_t parent = 0;
    bool closed = false;
  };
  // A node within this distance of the goal tries a straight leg to it.
  double connect_distance_m() const { return 1.75 * config_.cell_m; }
  bool valid(std::uint64_t key, const Vec3& p_W, const robot::RobotModel& robot,
             const MapQueries& map, const robot::Configuration& orientation_of);

  PathPlannerConfig config_;
  Vec3 origin_W_ = Vec3::Zero();                      // lattice anchor (the start position)
  std::unordered_map<std::uint64_t, bool> validity_;  // per lattice node, for origin_W_
  std::unordered_map<std::uint64_t, Node> nodes_;     // A* bookkeeping of one search
  // The start's whole lattice component, kept from a search that exhausted it (for origin_W_).
  std::unordered_set<std::uint64_t> component_;
  std::vector<robot::CollisionSphere> spheres_;
};

}  // namespace vantage::view_selection
