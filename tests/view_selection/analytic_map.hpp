// A MapQueries over an analytic world for view-selection tests: everything inside `known` is
// free except inside `obstacles`; everything else is unseen.
#pragma once

#include <vector>

#include "vantage/robot/free_flyer.hpp"
#include "vantage/view_selection/map_queries.hpp"

namespace vantage::view_selection::testing {

// A free-flyer configuration with the body at p, level, turned by yaw about z.
inline robot::Configuration at(const Vec3& p, double yaw = 0.0) {
  return robot::FreeFlyer::configuration_from_pose(make_pose(p, Vec3(0, 0, yaw)));
}

class AnalyticMap final : public MapQueries {
 public:
  Aabb known{Vec3(-1, -1, 0), Vec3(1, 1, 2)};
  std::vector<Aabb> obstacles;
  double voxel_m = 0.05;

  double voxel_size_m() const override { return voxel_m; }
  Aabb bounds_m() const override { return known; }
  bool is_unseen(const Vec3& p) const override { return !known.contains(p); }
  bool free_point(const Vec3& p) const {
    if (!known.contains(p)) return false;
    for (const Aabb& o : obstacles) {
      if (o.contains(p)) return false;
    }
    return true;
  }
  bool is_ball_free(const Vec3& c, double r) const override {
    for (double dx : {-r, 0.0, r}) {
      for (double dy : {-r, 0.0, r}) {
        for (double dz : {-r, 0.0, r}) {
          if (!free_point(c + Vec3(dx, dy, dz))) return false;
        }
      }
    }
    return true;
  }
  SegmentHit cast_segment(const Vec3& a, const Vec3& b) const override {
    const int n = std::max(1, static_cast<int>((b - a).norm() / (0.5 * voxel_m)));
    for (int i = 0; i <= n; ++i) {
      const Vec3 p = a + (b - a) * (static_cast<double>(i) / n);
      if (!known.contains(p)) return SegmentHit::kUnseen;
      if (!free_point(p)) return SegmentHit::kSurface;
    }
    return SegmentHit::kClear;
  }
};

}  // namespace vantage::view_selection::testing
