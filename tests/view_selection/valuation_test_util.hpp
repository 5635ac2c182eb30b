// Helpers shared by the valuation tests: camera poses, one-candidate-per-target inputs and the
// filters view selection applies first.
#pragma once

#include <vector>

#include "vantage/view_selection/valuation.hpp"

namespace vantage::view_selection::testing {

// Optical pose at p looking along `forward`, image upright.
inline Isometry3 camera_at(const Vec3& p, const Vec3& forward) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = look_rotation_optical(forward.normalized());
  T.translation() = p;
  return T;
}

// A valuation input with one target per pose, each with that pose as its only candidate.
struct OnePosePerTarget {
  std::vector<ViewTarget> targets;
  std::vector<CandidatePose> candidates;
  std::vector<std::uint32_t> begin;

  ValuationInput input(const MapQueries& map, const std::vector<Isometry3>& poses,
                       const Isometry3& here, const robot::RobotModel& robot,
                       const mapping::LabeledMesh* mesh, const robot::Configuration* start) {
    targets.clear();
    candidates.clear();
    begin.assign(1, 0);
    for (std::uint32_t i = 0; i < poses.size(); ++i) {
      targets.push_back({poses[i].translation(), Vec3::UnitX(), 0.0, i});
      candidates.push_back({poses[i], i, false});
      begin.push_back(i + 1);
    }
    return {map, targets, candidates, begin, here, robot, mesh, start};
  }
};

// candidate_feasible() of every candidate.
inline std::vector<std::uint8_t> feasibility(const ValuationInput& in) {
  std::vector<std::uint8_t> feasible(in.candidates.size());
  std::vector<robot::CollisionSphere> scratch;
  for (std::uint32_t c = 0; c < feasible.size(); ++c) {
    feasible[c] = candidate_feasible(in, c, scratch);
  }
  return feasible;
}

}  // namespace vantage::view_selection::testing
