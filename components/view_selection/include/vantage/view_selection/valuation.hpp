// Valuation plugins (paper alg. 1, VALUATEFRONTIERTRIS): one interface, chosen by name in config.
// A valuation receives the map, its labeled mesh (surface + frontier triangles), the view
// targets, each target's suggested camera poses, the camera pose at the start of planning and
// the robot model, and returns one value per target;
// targets are tried in decreasing order of value. Built in: "random-frontier", "distance-to-cam"
// (eq. 1), "info-gain" (eq. 2), "traversal-cost" (eq. 3), "info-traversal" (eq. 4),
// "combined-chdet-camdist" (eq. 5) and "global-tour" (a tour over frontier clusters); see
// info_gain_valuation.hpp, traversal_cost_valuation.hpp and global_tour_valuation.hpp. Users
// register their own with ValuationRegistry::add() before the run starts (docs/architecture.md
// shows how).
//
// Thread safety: a valuation instance is used by the view-selection thread only; the registry is
// safe to read concurrently once registration is over (register at start-up).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/common/yaml_reader.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/robot/robot_model.hpp"
#include "vantage/view_selection/map_queries.hpp"
#include "vantage/view_selection/view_target.hpp"

namespace vantage::view_selection {

// A suggested camera pose for a target, before filtering.
struct CandidatePose {
  Isometry3 T_W_C = Isometry3::Identity();  // optical frame
  std::uint32_t target = 0;                 // index into the target list
  bool from_here = false;  // a pure rotation at the planning start (look_from_here)
};

// What object modeling says about the update's mesh (paper §7.3), for valuations that favour
// finishing the objects: per triangle of ValuationInput::mesh, D_m, the geodesic distance (m)
// on the mesh to the nearest likely-changed surface triangle, +inf where it lies farther than
// geodesic_max_distance_m or on a part of the mesh with none; and the likely-changed
// triangles' centroids (world frame), whose straight-line distance bounds D_m from below where
// the geodesic was not computed.
struct ObjectContext {
  std::span<const double> changed_distance_m;  // one per mesh triangle
  std::span<const Vec3> changed_centroids_W;
  double geodesic_max_distance_m = 0.0;
  // D_m of triangle t: the geodesic when known, else the larger of geodesic_max_distance_m and
  // the distance from `p_W` (the triangle's centroid) to the nearest likely-changed centroid;
  // +inf when nothing is likely changed.
  double distance_m(std::uint32_t t, const Vec3& p_W) const;
};

struct ValuationInput {
  const MapQueries& map;
  std::span<const ViewTarget> targets;
  // All suggested poses; those of target i are candidates[candidate_begin[i] ..
  // candidate_begin[i + 1]).
  std::span<const CandidatePose> candidates;
  std::span<const std::uint32_t> candidate_begin;
  Isometry3 T_W_C_start;  // camera pose at the start of planning (where queued plans end)
  const robot::RobotModel& robot;
  // The labeled mesh of the same map (world frame); nullptr when the caller has none (analytic
  // test maps). Valuations that need it throw std::invalid_argument without it.
  const mapping::LabeledMesh* mesh = nullptr;
  // The robot configuration at the start of planning (T_W_C_start's), the seed of inverse
  // kinematics for valuations that check candidates as the filters do. Valuations that need it
  // throw std::invalid_argument without it.
  const robot::Configuration* plan_start = nullptr;
  // Object modeling's view of the mesh; nullptr when the run has no object modeling.
  const ObjectContext* objects = nullptr;
};

// Counters of one valuation instance over a run.
struct ValuationStats {
  std::uint64_t evaluations = 0;  // evaluate() calls
  std::uint64_t candidates = 0;   // candidate poses given, summed over the calls
  // Candidate poses that got the valuation's own per-pose computation: a render (info-gain,
  // info-traversal), a path (traversal-cost), a pose distance (distance-to-cam); none for
  // random-frontier, which values targets.
  std::uint64_t candidates_scored = 0;
  std::uint64_t last_candidates = 0;  // the same, for the last call
  std::uint64_t last_candidates_scored = 0;
};

class Valuation {
 public:
  virtual ~Valuation() = default;
  virtual std::string_view name() const = 0;
  // Writes values[i] for every target i (values.size() == targets.size()). Values must be
  // finite; targets with no candidate may get any value (they are skipped).
  virtual void evaluate(const ValuationInput& input, std::span<double> values) = 0;
  // Zeros for a valuation that does not count (count_evaluation()).
  const ValuationStats& stats() const { return stats_; }

  // Lazy valuation. A valuation whose value of a target follows from that target and its own
  // poses alone, and never exceeds value_bound(input, i, d) when every pose of target i lies at
  // least d meter-equivalents (eq. 1) from input.T_W_C_start, says so here: ViewSelector then
  // suggests poses for and values only the targets whose bound could still beat the best found,
  // in the order that valuing every target would give, and stops at the first it selects (an
  // update's work follows what is near the robot, not the size of the frontier).
  virtual bool values_targets_alone() const { return false; }
  // An upper bound of target i's value (input.candidates may be empty); +inf by default.
  virtual double value_bound(const ValuationInput& input, std::uint32_t i,
                             double min_pose_distance_me) const;
  // Target i's value, exactly what evaluate() writes for it; only for values_targets_alone()
  // (throws std::logic_error otherwise). Counts nothing: see count_lazy_evaluation().
  virtual double value_of(const ValuationInput& input, std::uint32_t i) const;
  // One lazy evaluation (an update's) over `candidates` poses, `scored` of which were valued.
  void count_lazy_evaluation(std::size_t candidates, std::size_t scored) {
    count_evaluation(candidates, scored);
  }

 protected:
  // For evaluate(): one call over `candidates` poses, `scored` of which were valued.
  void count_evaluation(std::size_t candidates, std::size_t scored);

 private:
  ValuationStats stats_;
};

// Parameters of the built-in valuations: the `valuation_options` section of a run config
// (docs/config.md lists every key).
struct InfoGainOptions {
  // Size of the rendered image: the run's camera scaled to it (the field of view is kept).
  int width_px = 160;
  int height_px = 120;
  // Render only candidates that pass static reachability and the robot's collision check (the
  // filters view selection applies first and that reject the others anyway).
  bool feasible_only = true;
  // Renders per update at most (0: no limit). Targets are taken nearest first (see
  // info_gain_valuation.hpp), each with all its candidates; the others are not scored.
  int max_renders = 400;
};
struct TraversalCostOptions {
  double grid_cell_m = 0.1;      // cell of the coarse free-space grid (map voxels are finer)
  double rotation_weight = 0.5;  // meter-equivalents per radian of rotation (eq. 1)
};
struct GlobalTourOptions {
  double cluster_cell_m = 0.4;        // frontier clustering cell (FrontierClustersConfig)
  double cluster_max_extent_m = 2.0;  // a cluster longer than this is cut in two
  double grid_cell_m = 0.2;           // free-space grid of the path costs between clusters
  double rotation_weight = 0.5;       // meter-equivalents per radian (eq. 1)
  // Grid searches from cluster viewpoints per update: new or moved clusters first, then the
  // oldest rows again; the pairs still without a search cost their straight-line distance.
  int max_searches_per_update = 4;
  int viewpoint_targets = 3;  // a cluster's targets (nearest its centroid) tried for a viewpoint
  // Keep the cluster nearest the previous tour's first one first (within half
  // cluster_max_extent_m): shorter paths in a small room, longer ones in the apartment
  // (docs/results.md), so off by default.
  bool commit_first_cluster = false;
  // Meter-equivalents per radian between the camera's last direction of travel and the straight
  // line to a cluster's viewpoint, added to the tour's first leg (FUEL's motion consistency): a
  // tour that turns back costs more than one that goes on.
  double heading_change_weight = 0.0;
  // Clusters whose viewpoint's grid path from the planning start is at most this long come first
  // in the tour, all of them (m; 0: none).
  double local_radius_m = 0.0;
  // Within local_radius_m, the targets go nearest first (view distance, as distance-to-cam)
  // instead of in the tour's order of their clusters.
  bool local_nearest_first = false;
};
struct ValuationOptions {
  InfoGainOptions info_gain;
  TraversalCostOptions traversal_cost;
  GlobalTourOptions global_tour;
  double info_traversal_alpha = 0.4;  // eq. 4: alpha * U_ig + (1 - alpha) * U_tr
  // Eq. 5's unit of D_m, m (the paper does not state it): D_m / unit enters the exponent.
  double combined_distance_unit_m = 1.0;
  // Reads the `valuation_options.*` keys (info_gain.{width_px, height_px, feasible_only,
  // max_renders},
  // traversal_cost.{grid_cell_m, rotation_weight}, info_traversal.alpha,
  // combined_chdet_camdist.distance_unit_m, global_tour.{cluster_cell_m, cluster_max_extent_m,
  // grid_cell_m, rotation_weight, max_searches_per_update, viewpoint_targets,
  // commit_first_cluster, heading_change_weight, local_radius_m, local_nearest_first}); throws
  // ConfigError.
  void read(YamlReader& reader);
  // Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

// What a factory gets: the run's seed, so that randomized valuations are reproducible, the
// sensor, for valuations that predict what a view would see, and the built-ins' parameters.
struct ValuationSetup {
  std::uint64_t seed = 0;
  CameraIntrinsics camera;  // the depth camera of the run (range limits included)
  ValuationOptions options;
};

using ValuationFactory = std::function<std::unique_ptr<Valuation>(const ValuationSetup&)>;

class ValuationRegistry {
 public:
  // The process-wide registry, with the built-in valuations registered.
  static ValuationRegistry& instance();
  // Registers a factory; throws std::invalid_argument if the name is taken or empty.
  void add(const std::string& name, ValuationFactory factory);
  // Throws std::invalid_argument "unknown valuation 'x' (expected one of a | b)".
  std::unique_ptr<Valuation> create(const std::string& name, const ValuationSetup& setup) const;
  // Throws what create() throws for an unknown name, without creating anything (for validating
  // configs before a run starts).
  void check_name(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  ValuationRegistry();
  std::vector<std::pair<std::string, ValuationFactory>> factories_;
};

// Whether candidate c passes static reachability (inverse kinematics from input.plan_start) and
// the robot's collision check in the map: the first two filters of view selection, which reject
// the others. `scratch` is reused (one per thread). Throws std::invalid_argument without
// input.plan_start.
bool candidate_feasible(const ValuationInput& input, std::uint32_t c,
                        std::vector<robot::CollisionSphere>& scratch);

// The targets sorted by increasing `key` (one per target); ties are broken by position, so that
// the order of equal keys does not depend on the order of the targets.
void order_targets(const ValuationInput& input, std::span<const double> key,
                   std::vector<std::uint32_t>& order);

// U = e^{-D_p(X)}: D_p the pose distance (eq. 1) from the planning start to the best candidate
// of the target.
class DistanceToCamValuation final : public Valuation {
 public:
  std::string_view name() const override { return "distance-to-cam"; }
  void evaluate(const ValuationInput& input, std::span<double> values) override;
  bool values_targets_alone() const override { return true; }
  double value_bound(const ValuationInput& input, std::uint32_t i,
                     double min_pose_distance_me) const override;
  double value_of(const ValuationInput& input, std::uint32_t i) const override;
};

// COMBINED-CHDET-CAMDIST (paper eq. 5): U = e^{-min(D_m, 10) - 0.4 D_p(X)}, D_m the geodesic
// distance on the map mesh from the target's triangle to the nearest likely-changed surface
// triangle (ObjectContext::distance_m), D_p the pose distance (eq. 1) from the planning start
// to the best candidate. Without object modeling (or with nothing likely changed) D_m counts as
// 10 everywhere: the valuation then orders targets as distance-to-cam does.
// D_m is in units of distance_unit_m (ValuationOptions::combined_distance_unit_m).
class CombinedChdetCamdistValuation final : public Valuation {
 public:
  explicit CombinedChdetCamdistValuation(double distance_unit_m = 1.0)
      : distance_unit_m_(distance_unit_m) {}
  std::string_view name() const override { return "combined-chdet-camdist"; }
  void evaluate(const ValuationInput& input, std::span<double> values) override;
  bool values_targets_alone() const override { return true; }
  double value_bound(const ValuationInput& input, std::uint32_t i,
                     double min_pose_distance_me) const override;
  double value_of(const ValuationInput& input, std::uint32_t i) const override;

 private:
  // min(D_m / unit, 10) of target i (10 without object modeling).
  double changed_distance(const ValuationInput& input, std::uint32_t i) const;
  double distance_unit_m_;
};

// A seeded uniform value in [0, 1] per target: a function of (seed, update, target position),
// so it does not depend on the order of the targets.
class RandomFrontierValuation final : public Valuation {
 public:
  explicit RandomFrontierValuation(std::uint64_t seed) : seed_(seed) {}
  std::string_view name() const override { return "random-frontier"; }
  void evaluate(const ValuationInput& input, std::span<double> values) override;

 private:
  std::uint64_t seed_;
  std::uint64_t calls_ = 0;
};

}  // namespace vantage::view_selection
