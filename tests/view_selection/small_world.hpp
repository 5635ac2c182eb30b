// A small, realistic view-selection case for the valuation tests: SIMENV1 mapped (5 cm voxels)
// from a few frames taken while the free-flyer turns in place at its start pose, the labeled
// mesh of that map, its frontier view targets and the poses a ViewSelector suggests for them
// (rotations in place included). Built once per test binary (about a second).
#pragma once

#include <memory>
#include <vector>

#include "vantage/mapping/mesh.hpp"
#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/robot/free_flyer.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/view_selection/snapshot_queries.hpp"
#include "vantage/view_selection/view_selector.hpp"

namespace vantage::view_selection::testing {

struct SmallWorld {
  sim::Scene scene;
  CameraIntrinsics camera;  // the run's camera (160 x 120, the Kinect's field of view)
  std::vector<std::shared_ptr<const mapping::MapSnapshot>> snapshots;  // after each frame
  std::unique_ptr<SnapshotQueries> map;                                // the last snapshot
  mapping::LabeledMesh mesh;
  std::vector<ViewTarget> targets;
  std::vector<CandidatePose> candidates;
  std::vector<std::uint32_t> candidate_begin;
  std::unique_ptr<robot::FreeFlyer> robot;
  robot::Configuration start;
  Isometry3 T_W_C_start = Isometry3::Identity();

  ValuationInput input() const {
    return {*map, targets, candidates, candidate_begin, T_W_C_start, *robot, &mesh, &start};
  }
};

// Frontier targets are subsampled at 15 cm (coarser than a run's 5 cm keeps the tests quick).
inline const SmallWorld& small_world() {
  static const SmallWorld world = [] {
    SmallWorld w;
    w.scene = sim::load_scene("config/scenes/simenv1.yaml");
    w.camera = CameraIntrinsics{}.scaled(0.25);
    mapping::MapConfig mc;
    mc.voxel_size_m = 0.05;
    mc.truncation_voxels = 2;
    mc.bounds_m = w.scene.bounds;
    mapping::TsdfMap tsdf(mc);
    const Vec3 start_W = w.scene.start_pose.translation();
    tsdf.carve_free(mapping::FreeRegion::cube(start_W, 0.4));
    const sim::DepthCamera camera(w.scene, w.camera);
    DepthFrame frame;
    for (const double yaw : {0.0, 0.7, -0.7, 1.4}) {
      Isometry3 T_W_B = w.scene.start_pose;
      T_W_B.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix() * T_W_B.linear();
      camera.render(optical_from_body(T_W_B), frame);
      tsdf.integrate(frame);
      w.snapshots.push_back(std::make_shared<const mapping::MapSnapshot>(tsdf.snapshot()));
    }
    w.map = std::make_unique<SnapshotQueries>(w.snapshots.back());
    w.mesh = mapping::mesh_whole_map(*w.snapshots.back());
    std::vector<FrontierTriangle> frontier;
    extract_frontier_triangles(w.mesh, frontier);
    w.targets = extract_view_targets(frontier, 0.15);
    w.robot = std::make_unique<robot::FreeFlyer>(robot::FreeFlyerConfig{w.scene.bounds, 0.1});
    w.start = robot::FreeFlyer::configuration_from_pose(w.scene.start_pose);
    w.T_W_C_start = w.robot->camera_pose(w.start);
    // Rotations in place are offered like the other poses: from inside the initial carve they
    // are the candidates that can be reached, which the valuation tests need.
    ViewSelectionConfig suggestion;
    suggestion.look_from_here_only_when_stuck = false;
    const ViewSelector selector(suggestion,
                                ValuationRegistry::instance().create("distance-to-cam", {}));
    w.candidate_begin.assign(1, 0);
    for (std::uint32_t i = 0; i < w.targets.size(); ++i) {
      selector.suggest_viewing_poses(w.targets[i], i, w.T_W_C_start, w.candidates);
      w.candidate_begin.push_back(static_cast<std::uint32_t>(w.candidates.size()));
    }
    return w;
  }();
  return world;
}

}  // namespace vantage::view_selection::testing
