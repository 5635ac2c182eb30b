// The oracle (`vantage oracle CONFIG`): how far and how long a robot that knew the scene would
// need to observe every observable surface sample, the yardstick for the online runs.
//
//  1. Samples: the ground truth's observable surface samples at `samples_per_m2` (coarser than a
//     run's, the count keeps the set cover quick).
//  2. Candidate views: camera positions on a lattice of `position_step_m` inside the bounds whose
//     robot ball (the run's robot_radius_m) is clear of the scene, at `heights_m`, each looking
//     at 8 yaws and 3 pitches (0.3 rad up, 0.3 and 0.9 rad down).
//  3. A view observes a sample when the sample lies inside its image within the camera's range,
//     faces it (angle between the normal and the ray back to the camera under the ground truth's
//     max_incidence_rad), and nothing of the true scene lies between them (Embree).
//  4. Greedy set cover (lazy: a view's gain is recomputed only when it reaches the top of the
//     queue) until every sample that some candidate observes is observed.
//  5. The views in the order of a tour from the start pose (tour.hpp, the same heuristic as
//     global-tour), with path lengths through a free-space grid of the true scene plus 0.5 m-eq per
//     radian of rotation (eq. 1).
//  6. Time: the tour's meter-equivalents at D_map per T_map, plus one T_map per view (a frame).
//
// Thread safety: pure function; parallel inside (TBB).
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/controller/run_config.hpp"

namespace vantage::controller {

struct OracleConfig {
  double samples_per_m2 = 400.0;  // about one sample per 5 x 5 cm
  double position_step_m = 0.5;
  std::vector<double> heights_m = {0.5, 1.2, 1.9};
  double grid_cell_m = 0.2;  // the free-space grid of the path costs
};

struct OracleResult {
  std::size_t samples = 0;            // observable samples to cover
  std::size_t coverable_samples = 0;  // of those, observed by some candidate
  std::size_t candidate_views = 0;
  std::vector<Isometry3> views;  // T_W_C of the chosen views, in tour order
  double distance_m = 0.0;       // path length of the tour
  double distance_me = 0.0;      // with the rotations (eq. 1)
  double time_s = 0.0;           // at D_map per T_map, one T_map per view
};

// Throws ConfigError / std::runtime_error for a bad config or scene.
OracleResult compute_oracle(const RunConfig& config, const OracleConfig& oracle = {});
// oracle.json: the figures and the views.
std::string oracle_json(const RunConfig& config, const OracleResult& r);
// `vantage oracle CONFIG [--set k=v]... [--step M] [--out DIR]`: writes DIR/oracle.json atomically
// (default DIR results/<config>-oracle) and prints the figures. Returns the exit code (2: one-line
// error).
int oracle_command(const std::filesystem::path& config, const std::vector<std::string>& overrides,
                   const std::filesystem::path& out_dir, const OracleConfig& oracle,
                   std::ostream& out, std::ostream& err);

}  // namespace vantage::controller
