#include "vantage/view_selection/valuation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "vantage/view_selection/global_tour_valuation.hpp"
#include "vantage/view_selection/info_gain_valuation.hpp"
#include "vantage/view_selection/info_traversal_valuation.hpp"
#include "vantage/view_selection/planner.hpp"
#include "vantage/view_selection/traversal_cost_valuation.hpp"

namespace vantage::view_selection {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t bits_of(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}

// min over target i's poses of the robot's view_distance_me from the start, the rotation term only
// for poses whose translation alone is below the best so far. +inf: none.
double nearest_view_distance_me(const ValuationInput& input, std::size_t i) {
  double best = std::numeric_limits<double>::infinity();
  const Vec3& here = input.T_W_C_start.translation();
  for (std::uint32_t c = input.candidate_begin[i]; c < input.candidate_begin[i + 1]; ++c) {
    const Isometry3& T = input.candidates[c].T_W_C;
    if ((T.translation() - here).norm() >= best) continue;
    best = std::min(best, input.robot.view_distance_me(input.T_W_C_start, T));
  }
  return best;
}

}  // namespace

void Valuation::count_evaluation(std::size_t candidates, std::size_t scored) {
  ++stats_.evaluations;
  stats_.candidates += candidates;
  stats_.candidates_scored += scored;
  stats_.last_candidates = candidates;
  stats_.last_candidates_scored = scored;
}

void ValuationOptions::read(YamlReader& r) {
  if (auto ig = r.optional_child("info_gain")) {
    ig->read("width_px", info_gain.width_px, Range{1, 4096});
    ig->read("height_px", info_gain.height_px, Range{1, 4096});
    ig->read("feasible_only", info_gain.feasible_only);
    ig->read("max_renders", info_gain.max_renders, Range{0, 1e9});
    ig->finish();
  }
  if (auto tc = r.optional_child("traversal_cost")) {
    tc->read("grid_cell_m", traversal_cost.grid_cell_m, Range{0.02, 1.0});
    tc->read("rotation_weight", traversal_cost.rotation_weight, Range::non_negative());
    tc->finish();
  }
  if (auto it = r.optional_child("info_traversal")) {
    it->read("alpha", info_traversal_alpha, Range::unit());
    it->finish();
  }
  if (auto cc = r.optional_child("combined_chdet_camdist")) {
    cc->read("distance_unit_m", combined_distance_unit_m, Range{1e-3, 10.0});
    cc->finish();
  }
  if (auto gt = r.optional_child("global_tour")) {
    gt->read("cluster_cell_m", global_tour.cluster_cell_m, Range{0.05, 5.0});
    gt->read("cluster_max_extent_m", global_tour.cluster_max_extent_m, Range{0.05, 100.0});
    gt->read("grid_cell_m", global_tour.grid_cell_m, Range{0.02, 1.0});
    gt->read("rotation_weight", global_tour.rotation_weight, Range::non_negative());
    gt->read("max_searches_per_update", global_tour.max_searches_per_update, Range{0, 1000});
    gt->read("viewpoint_targets", global_tour.viewpoint_targets, Range{1, 1000});
    gt->read("commit_first_cluster", global_tour.commit_first_cluster);
    gt->read("heading_change_weight", global_tour.heading_change_weight, Range::non_negative());
    gt->read("local_radius_m", global_tour.local_radius_m, Range::non_negative());
    gt->read("local_nearest_first", global_tour.local_nearest_first);
    gt->finish();
  }
  r.finish();
}

void ValuationOptions::validate() const {
  auto check = [](bool ok, const char* field, const char* expected) {
    if (!ok) {
      throw std::invalid_argument(std::string("valuation_options.") + field + ": expected " +
                                  expected);
    }
  };
  check(info_gain.width_px >= 1 && info_gain.width_px <= 4096, "info_gain.width_px",
        "an integer in [1, 4096]");
  check(info_gain.height_px >= 1 && info_gain.height_px <= 4096, "info_gain.height_px",
        "an integer in [1, 4096]");
  check(info_gain.max_renders >= 0, "info_gain.max_renders", "an integer >= 0 (0: no limit)");
  check(traversal_cost.grid_cell_m >= 0.02 && traversal_cost.grid_cell_m <= 1.0,
        "traversal_cost.grid_cell_m", "a cell size in [0.02, 1] m");
  check(std::isfinite(traversal_cost.rotation_weight) && traversal_cost.rotation_weight >= 0,
        "traversal_cost.rotation_weight", "a weight >= 0 m per rad");
  check(info_traversal_alpha >= 0 && info_traversal_alpha <= 1, "info_traversal.alpha",
        "a weight in [0, 1]");
  check(combined_distance_unit_m >= 1e-3 && combined_distance_unit_m <= 10.0,
        "combined_chdet_camdist.distance_unit_m", "a length in [0.001, 10] m");
  const GlobalTourOptions& g = global_tour;
  check(g.cluster_cell_m >= 0.05 && g.cluster_cell_m <= 5.0, "global_tour.cluster_cell_m",
        "a cell size in [0.05, 5] m");
  check(g.cluster_max_extent_m >= 0.05 && g.cluster_max_extent_m <= 100.0,
        "global_tour.cluster_max_extent_m", "a length in [0.05, 100] m");
  check(g.grid_cell_m >= 0.02 && g.grid_cell_m <= 1.0, "global_tour.grid_cell_m",
        "a cell size in [0.02, 1] m");
  check(std::isfinite(g.rotation_weight) && g.rotation_weight >= 0, "global_tour.rotation_weight",
        "a weight >= 0 m per rad");
  check(g.max_searches_per_update >= 0 && g.max_searches_per_update <= 1000,
        "global_tour.max_searches_per_update", "an integer in [0, 1000]");
  check(std::isfinite(g.heading_change_weight) && g.heading_change_weight >= 0,
        "global_tour.heading_change_weight", "a non-negative number");
  check(std::isfinite(g.local_radius_m) && g.local_radius_m >= 0, "global_tour.local_radius_m",
        "a length >= 0 m");
  check(g.viewpoint_targets >= 1 && g.viewpoint_targets <= 1000, "global_tour.viewpoint_targets",
        "an integer in [1, 1000]");
}

bool candidate_feasible(const ValuationInput& input, std::uint32_t c,
                        std::vector<robot::CollisionSphere>& scratch) {
  if (input.plan_start == nullptr) {
    throw std::invalid_argument("valuation: the planning start configuration is required");
  }
  const auto q =
      input.robot.configuration_for_camera_pose(input.candidates[c].T_W_C, *input.plan_start);
  return q && InterpolationPlanner::is_collision_free(input.robot, input.map, *q, scratch);
}

void order_targets(const ValuationInput& input, std::span<const double> key,
                   std::vector<std::uint32_t>& order) {
  order.resize(input.targets.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (key[a] != key[b]) return key[a] < key[b];
    const Vec3 &pa = input.targets[a].position_W, &pb = input.targets[b].position_W;
    return std::lexicographical_compare(pa.data(), pa.data() + 3, pb.data(), pb.data() + 3);
  });
}

double Valuation::value_bound(const ValuationInput&, std::uint32_t, double) const {
  return std::numeric_limits<double>::infinity();
}

double Valuation::value_of(const ValuationInput&, std::uint32_t) const {
  throw std::logic_error("valuation '" + std::string(name()) +
                         "' does not value targets alone (values_targets_alone() is false)");
}

void DistanceToCamValuation::evaluate(const ValuationInput& input, std::span<double> values) {
  for (std::uint32_t i = 0; i < input.targets.size(); ++i) values[i] = value_of(input, i);
  count_evaluation(input.candidates.size(), input.candidates.size());
}

double DistanceToCamValuation::value_bound(const ValuationInput&, std::uint32_t,
                                           double min_pose_distance_me) const {
  return std::exp(-min_pose_distance_me);
}

double DistanceToCamValuation::value_of(const ValuationInput& input, std::uint32_t i) const {
  const double best = nearest_view_distance_me(input, i);
  return std::isfinite(best) ? std::exp(-best) : 0.0;
}

double ObjectContext::distance_m(std::uint32_t t, const Vec3& p_W) const {
  if (t < changed_distance_m.size() && std::isfinite(changed_distance_m[t]))
    return changed_distance_m[t];
  double nearest_sq = std::numeric_limits<double>::infinity();
  for (const Vec3& c : changed_centroids_W)
    nearest_sq = std::min(nearest_sq, (c - p_W).squaredNorm());
  return std::isfinite(nearest_sq) ? std::max(geodesic_max_distance_m, std::sqrt(nearest_sq))
                                   : std::numeric_limits<double>::infinity();
}

namespace {
// Eq. 5's constants: D_m capped at 10 units, D_p weighted by 0.4.
constexpr double kMaxChangedDistance = 10.0;
constexpr double kPoseWeight = 0.4;
}  // namespace

double CombinedChdetCamdistValuation::changed_distance(const ValuationInput& input,
                                                       std::uint32_t i) const {
  const ViewTarget& target = input.targets[i];
  return input.objects ? std::min(input.objects->distance_m(target.triangle, target.position_W) /
                                      distance_unit_m_,
                                  kMaxChangedDistance)
                       : kMaxChangedDistance;
}

void CombinedChdetCamdistValuation::evaluate(const ValuationInput& input,
                                             std::span<double> values) {
  for (std::uint32_t i = 0; i < input.targets.size(); ++i) values[i] = value_of(input, i);
  count_evaluation(input.candidates.size(), input.candidates.size());
}

double CombinedChdetCamdistValuation::value_bound(const ValuationInput& input, std::uint32_t i,
                                                  double min_pose_distance_me) const {
  return std::exp(-changed_distance(input, i) - kPoseWeight * min_pose_distance_me);
}

double CombinedChdetCamdistValuation::value_of(const ValuationInput& input, std::uint32_t i) const {
  const double best = nearest_view_distance_me(input, i);
  return std::isfinite(best) ? std::exp(-changed_distance(input, i) - kPoseWeight * best) : 0.0;
}

void RandomFrontierValuation::evaluate(const ValuationInput& input, std::span<double> values) {
  ++calls_;
  count_evaluation(input.candidates.size(), 0);  // it values targets, not poses
  for (std::size_t i = 0; i < input.targets.size(); ++i) {
    const Vec3& p = input.targets[i].position_W;
    std::uint64_t h = splitmix64(seed_ ^ splitmix64(calls_));
    h = splitmix64(h ^ bits_of(p.x()));
    h = splitmix64(h ^ bits_of(p.y()));
    h = splitmix64(h ^ bits_of(p.z()));
    values[i] = static_cast<double>(h >> 11) * 0x1.0p-53;  // uniform in [0, 1)
  }
}

ValuationRegistry::ValuationRegistry() {
  add("distance-to-cam",
      [](const ValuationSetup&) { return std::make_unique<DistanceToCamValuation>(); });
  add("combined-chdet-camdist", [](const ValuationSetup& setup) {
    return std::make_unique<CombinedChdetCamdistValuation>(setup.options.combined_distance_unit_m);
  });
  add("random-frontier", [](const ValuationSetup& setup) {
    return std::make_unique<RandomFrontierValuation>(setup.seed);
  });
  add("info-gain", [](const ValuationSetup& setup) {
    return std::make_unique<InfoGainValuation>(setup.camera, setup.options.info_gain);
  });
  add("traversal-cost", [](const ValuationSetup& setup) {
    return std::make_unique<TraversalCostValuation>(setup.options.traversal_cost);
  });
  add("info-traversal", [](const ValuationSetup& setup) {
    return std::make_unique<InfoTraversalValuation>(setup.camera, setup.options);
  });
  add("global-tour", [](const ValuationSetup& setup) {
    return std::make_unique<GlobalTourValuation>(setup.options.global_tour);
  });
}

ValuationRegistry& ValuationRegistry::instance() {
  static ValuationRegistry registry;
  return registry;
}

void ValuationRegistry::add(const std::string& name, ValuationFactory factory) {
  if (name.empty() || !factory) {
    throw std::invalid_argument("valuation registry: a name and a factory are required");
  }
  for (const auto& [n, f] : factories_) {
    if (n == name) throw std::invalid_argument("valuation '" + name + "' is already registered");
  }
  factories_.emplace_back(name, std::move(factory));
}

std::unique_ptr<Valuation> ValuationRegistry::create(const std::string& name,
                                                     const ValuationSetup& setup) const {
  for (const auto& [n, f] : factories_) {
    if (n == name) return f(setup);
  }
  check_name(name);  // throws: `name` is not registered
  return nullptr;
}

void ValuationRegistry::check_name(const std::string& name) const {
  for (const auto& [n, f] : factories_) {
    if (n == name) return;
  }
  std::string list;
  for (const auto& n : names()) list += (list.empty() ? "" : " | ") + n;
  throw std::invalid_argument("unknown valuation '" + name + "' (expected one of " + list + ")");
}

std::vector<std::string> ValuationRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [n, f] : factories_) out.push_back(n);
  return out;
}

}  // namespace vantage::view_selection
