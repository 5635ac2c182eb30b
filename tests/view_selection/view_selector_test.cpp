#include "vantage/view_selection/view_selector.hpp"

#include <gtest/gtest.h>

#include "analytic_map.hpp"
#include "vantage/robot/free_flyer.hpp"
#include "vantage/robot/serial_arm.hpp"

namespace vantage::view_selection {
namespace {

class ViewSelectorTest : public ::testing::Test {
 protected:
  ViewSelector make(const std::string& valuation = "distance-to-cam") {
    ViewSelectionConfig c;
    c.look_from_here = false;
    return ViewSelector(c, ValuationRegistry::instance().create(valuation, {7, {}, {}}));
  }
  UpdateInput input(std::span<const FrontierTriangle> frontier, bool settled = false,
                    const CameraIntrinsics* camera = nullptr) {
    return {map, frontier, robot, start, 0.1, settled, nullptr, camera};
  }
  robot::FreeFlyer robot{{Aabb{Vec3(-2, -2, 0), Vec3(2, 2, 2)}, 0.1}};
  testing::AnalyticMap map;
  robot::Configuration start =
      robot::FreeFlyer::configuration_from_pose(make_pose(Vec3(-0.2, 0.1, 1), Vec3::Zero()));
};

// distance-to-cam valued for every target at once (as a valuation that does not value targets
// alone is).
class EagerDistanceToCam final : public Valuation {
 public:
  std::string_view name() const override { return "distance-to-cam (eager)"; }
  void evaluate(const ValuationInput& input, std::span<double> values) override {
    inner_.evaluate(input, values);
  }

 private:
  DistanceToCamValuation inner_;
};

// distance-to-cam values each target alone, so the selector values it lazily, best bound
// first: it must try the same targets and poses in the same order, and select the same, as
// valuing every target first does, with fewer poses suggested.
TEST_F(ViewSelectorTest, LazyValuationSelectsAsValuingEveryTarget) {
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(1, 2, 2)};
  map.obstacles.push_back({Vec3(0.5, -2, 0), Vec3(0.6, 0.4, 2)});  // hides the nearer targets
  std::vector<FrontierTriangle> frontier;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 6; ++j)
      frontier.push_back({Vec3(1.0, -1.8 + 0.3 * i, 0.2 + 0.3 * j), -Vec3::UnitX(), 1e-3});
  ViewSelectionConfig c;
  c.look_from_here = false;
  ViewSelector lazy(c, std::make_unique<DistanceToCamValuation>());
  ViewSelector eager(c, std::make_unique<EagerDistanceToCam>());
  std::uint64_t tried = 0, updates = 0, lazy_poses = 0, eager_poses = 0;
  for (int step = 0; step < 8; ++step) {
    start = robot::FreeFlyer::configuration_from_pose(make_pose(
        Vec3(-1.5 + 0.25 * step, -1.0 + 0.2 * step, 0.5 + 0.1 * step), Vec3(0.0, 0.0, 0.4 * step)));
    lazy.reset();
    eager.reset();
    const UpdateResult a = lazy.update(input(frontier));
    const UpdateResult b = eager.update(input(frontier));
    ASSERT_EQ(a.status, b.status) << "step " << step;
    ASSERT_EQ(a.plan.has_value(), b.plan.has_value()) << "step " << step;
    if (a.plan) {
      EXPECT_EQ(a.plan->goal, b.plan->goal) << "step " << step;
    }
    ASSERT_EQ(lazy.current_target().has_value(), eager.current_target().has_value());
    if (lazy.current_target()) {
      EXPECT_EQ(lazy.current_target()->target.position_W,
                eager.current_target()->target.position_W);
    }
    const ViewSelectionStats &l = lazy.stats(), &e = eager.stats();
    EXPECT_EQ(l.targets_tried, e.targets_tried) << "step " << step;
    EXPECT_EQ(l.plans_tried, e.plans_tried) << "step " << step;
    EXPECT_EQ(l.rejected.visibility, e.rejected.visibility) << "step " << step;
    EXPECT_EQ(l.rejected.collision, e.rejected.collision) << "step " << step;
    tried += e.targets_tried;
    updates += e.updates;
    lazy_poses += l.candidates_suggested;
    eager_poses += e.candidates_suggested;
  }
  EXPECT_GT(tried, updates);  // some targets failed: the order beyond the first one mattered
  EXPECT_LT(lazy_poses, eager_poses);  // in a 4 m room the bound (less 1.4 m) prunes little
}

TEST_F(ViewSelectorTest, NoFrontierEndsTheRun) {
  ViewSelector s = make();
  EXPECT_EQ(s.update(input({})).status, UpdateStatus::kNoFrontier);
}

TEST_F(ViewSelectorTest, SelectsTheNearestTargetAndKeepsIt) {
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(1, 2, 2)};  // unseen beyond x = 1
  const std::vector<FrontierTriangle> frontier = {
      {Vec3(1.0, 0.0, 1.0), -Vec3::UnitX(), 1e-3},  // near
      {Vec3(1.0, 1.8, 1.0), -Vec3::UnitX(), 1e-3},  // far
  };
  ViewSelector s = make();
  const UpdateResult first = s.update(input(frontier));
  ASSERT_EQ(first.status, UpdateStatus::kSelected);
  ASSERT_TRUE(first.plan.has_value());
  EXPECT_LE(first.plan->length_me, 0.1 + 1e-9);
  ASSERT_TRUE(s.current_target());
  EXPECT_EQ(s.current_target()->target.position_W, frontier[0].centroid_W);
  const UpdateResult second = s.update(input(frontier));
  EXPECT_EQ(second.status, UpdateStatus::kContinued);
  EXPECT_EQ(s.stats().view_targets, 1u);
}

TEST_F(ViewSelectorTest, ResetStartsANewSelection) {
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(1, 2, 2)};
  const std::vector<FrontierTriangle> frontier = {{Vec3(1.0, 0.0, 1.0), -Vec3::UnitX(), 1e-3}};
  ViewSelector s = make();
  const UpdateResult first = s.update(input(frontier));
  ASSERT_EQ(first.status, UpdateStatus::kSelected);
  s.reset();
  EXPECT_FALSE(s.current_target());
  EXPECT_EQ(s.stats().updates, 0u);
  const UpdateResult again = s.update(input(frontier));
  EXPECT_EQ(again.status, UpdateStatus::kSelected);  // not kContinued
  ASSERT_TRUE(again.plan && first.plan);
  EXPECT_TRUE(again.plan->goal.isApprox(first.plan->goal));
  EXPECT_EQ(s.stats().view_targets, 1u);
}

TEST_F(ViewSelectorTest, TargetBehindAnObstacleIsDroppedByVisibility) {
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(1, 2, 2)};
  // A wall between every suggested pose and the target.
  map.obstacles.push_back({Vec3(0.8, -2, 0), Vec3(0.9, 2, 2)});
  const std::vector<FrontierTriangle> frontier = {{Vec3(1.0, 0, 1.0), -Vec3::UnitX(), 1e-3}};
  ViewSelector s = make();
  EXPECT_EQ(s.update(input(frontier)).status, UpdateStatus::kNoPlannableFrontier);
  EXPECT_GT(s.stats().rejected.visibility, 0u);
  EXPECT_EQ(s.stats().plans_tried, 0u);
}

// Stuck where it rests, the robot goes back to where the run started and selects again there;
// stuck there too, the run ends (no second return without a selection in between).
TEST_F(ViewSelectorTest, StuckItReturnsToTheStartOnceBeforeTheRunEnds) {
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(1, 2, 2)};
  map.obstacles.push_back({Vec3(0.8, -2, 0), Vec3(0.9, 2, 2)});  // hides the target from all
  const std::vector<FrontierTriangle> frontier = {{Vec3(1.0, 0, 1.0), -Vec3::UnitX(), 1e-3}};
  ViewSelectionConfig c;
  c.look_from_here = false;
  c.return_to_start_when_stuck = true;
  ViewSelector s(c, ValuationRegistry::instance().create("distance-to-cam", {7, {}, {}}));
  const robot::Configuration home = start;
  EXPECT_EQ(s.update(input({})).status, UpdateStatus::kNoFrontier);  // the run starts here

  start = robot::FreeFlyer::configuration_from_pose(make_pose(Vec3(-1.0, 0.1, 1), Vec3::Zero()));
  // Not yet at rest: no return.
  EXPECT_EQ(s.update(input(frontier)).status, UpdateStatus::kNoPlannableFrontier);
  const UpdateResult back = s.update(input(frontier, true));
  ASSERT_EQ(back.status, UpdateStatus::kSelected);
  ASSERT_TRUE(back.plan.has_value());
  EXPECT_EQ(back.plan->goal, home);
  ASSERT_TRUE(s.current_target() && s.current_target()->to_start);
  EXPECT_EQ(s.stats().returns_to_start, 1u);
  EXPECT_EQ(s.stats().view_targets, 0u);
  // On the way the return goes on; there, it waits for the view from there.
  EXPECT_EQ(s.update(input(frontier)).status, UpdateStatus::kContinued);
  start = home;
  EXPECT_EQ(s.update(input(frontier)).status, UpdateStatus::kWaiting);
  EXPECT_FALSE(s.current_target());
  EXPECT_EQ(s.update(input(frontier, true)).status, UpdateStatus::kNoPlannableFrontier);
  EXPECT_EQ(s.stats().returns_to_start, 1u);

  // Off by default: the run ends where the robot rests.
  ViewSelector off = make();
  (void)off.update(input({}));
  start = robot::FreeFlyer::configuration_from_pose(make_pose(Vec3(-1.0, 0.1, 1), Vec3::Zero()));
  EXPECT_EQ(off.update(input(frontier, true)).status, UpdateStatus::kNoPlannableFrontier);
}

TEST_F(ViewSelectorTest, BlockedStraightPathsGoRoundTheWallAndReachTheTarget) {
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(1, 2, 2)};
  // A wall across every straight path from the start to the poses that see the target; the
  // way round is the gap at y > 0.8.
  map.obstacles.push_back({Vec3(0.2, -2, 0), Vec3(0.3, 0.8, 2)});
  const std::vector<FrontierTriangle> frontier = {{Vec3(1.0, 0, 1.0), -Vec3::UnitX(), 1e-3}};
  ViewSelector s = make();
  UpdateResult r = s.update(input(frontier));
  ASSERT_EQ(r.status, UpdateStatus::kSelected)
      << s.stats().plans_tried << " " << s.stats().rejected.collision << " "
      << s.stats().rejected.visibility << " " << s.stats().rejected.reachability;
  EXPECT_EQ(s.stats().plans_via_path, 1u);
  ASSERT_TRUE(s.current_target());
  EXPECT_FALSE(s.current_target()->via.empty());
  const robot::Configuration goal = s.current_target()->goal;
  std::vector<robot::CollisionSphere> scratch;
  int updates = 0;
  while (r.plan && updates < 200) {
    ASSERT_TRUE(InterpolationPlanner::is_collision_free(robot, map, r.plan->end, scratch));
    start = r.plan->end;
    r = s.update(input(frontier));
    ++updates;
  }
  EXPECT_EQ(r.status, UpdateStatus::kWaiting);
  EXPECT_LT(robot.distance(start, goal), 1e-9);
  EXPECT_EQ(s.stats().view_targets, 1u);
  EXPECT_EQ(s.stats().plans_succeeded, s.stats().plans_tried);
}

// A target beside the camera, facing it. Rotations in place are offered only when no other pose
// can be planned to (inside a small known cube, like the initial carve); offered always, the
// rotation wins as the nearest pose.
TEST_F(ViewSelectorTest, LookFromHereOnlyWhenNothingElseCanBePlannedTo) {
  const Vec3 here = robot.camera_pose(start).translation();
  const std::vector<FrontierTriangle> frontier = {
      {here + Vec3(0.0, 1.2, 0.0), -Vec3::UnitY(), 1e-3}};
  ViewSelectionConfig c;
  const auto run = [&](const ViewSelectionConfig& config, std::uint64_t& fallbacks) {
    ViewSelector s(config, ValuationRegistry::instance().create("distance-to-cam", {7, {}, {}}));
    const UpdateResult r = s.update(input(frontier));
    fallbacks = s.stats().look_from_here_fallbacks;
    EXPECT_EQ(r.status, UpdateStatus::kSelected);
    return r.plan ? (robot.camera_pose(r.plan->end).translation() - here).norm() : -1.0;
  };
  std::uint64_t fallbacks = 0;
  map.known = Aabb{here - Vec3::Constant(0.25), here + Vec3::Constant(0.25)};
  EXPECT_LT(run(c, fallbacks), 1e-9);  // turned in place
  EXPECT_EQ(fallbacks, 1u);
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(2, 2, 2)};
  EXPECT_GT(run(c, fallbacks), 0.01);  // moved toward a pose along the normal
  EXPECT_EQ(fallbacks, 0u);
  c.look_from_here_only_when_stuck = false;
  EXPECT_LT(run(c, fallbacks), 1e-9);
  EXPECT_EQ(fallbacks, 0u);
}

// Where the queued plans end, the camera looks along +x at the near target: until the map holds
// that view it is skipped for the far one, and with nothing else it waits instead of ending.
TEST_F(ViewSelectorTest, TargetInTheQueuedViewIsSkippedUntilTheMapShowsThatView) {
  const Isometry3 T_W_C = robot.camera_pose(start);
  ASSERT_TRUE((T_W_C.linear() * Vec3::UnitZ()).isApprox(Vec3::UnitX(), 1e-9));
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(1, 2, 2)};  // unseen beyond x = 1
  const std::vector<FrontierTriangle> frontier = {
      {Vec3(1.0, 0.0, 1.0), -Vec3::UnitX(), 1e-3},  // 1.2 m ahead, in view
      {Vec3(1.0, 1.8, 1.0), -Vec3::UnitX(), 1e-3},  // 55 deg off the axis, out of view
  };
  const CameraIntrinsics camera;  // 640 x 480, 0.5 ... 4 m
  const auto selected = [&](ViewSelector& s, std::span<const FrontierTriangle> f, bool settled) {
    const UpdateResult r = s.update(input(f, settled, &camera));
    return std::pair(r.status, s.current_target() ? s.current_target()->target.position_W
                                                  : Vec3::Constant(-9.0));
  };
  {
    ViewSelector s = make();
    EXPECT_EQ(selected(s, frontier, false),
              std::pair(UpdateStatus::kSelected, frontier[1].centroid_W));
    EXPECT_EQ(s.stats().targets_in_queued_view, 1u);
    EXPECT_EQ(s.stats().view_targets, 1u);
  }
  {
    ViewSelector s = make();  // the map already shows the view from there: nothing is skipped
    EXPECT_EQ(selected(s, frontier, true),
              std::pair(UpdateStatus::kSelected, frontier[0].centroid_W));
    EXPECT_EQ(s.stats().targets_in_queued_view, 0u);
  }
  {
    ViewSelector s = make();
    const auto near = std::span(frontier).first(1);
    EXPECT_EQ(selected(s, near, false).first, UpdateStatus::kWaiting);
    EXPECT_EQ(s.stats().view_targets, 0u);
    EXPECT_EQ(selected(s, near, true), std::pair(UpdateStatus::kSelected, frontier[0].centroid_W));
  }
  {
    // Out of range (max_range_m below the target's depth), or skipping turned off: selected.
    CameraIntrinsics short_range = camera;
    short_range.max_range_m = 1.0;
    ViewSelector s = make();
    EXPECT_EQ(s.update(input(frontier, false, &short_range)).status, UpdateStatus::kSelected);
    EXPECT_EQ(s.current_target()->target.position_W, frontier[0].centroid_W);
    ViewSelectionConfig c;
    c.look_from_here = false;
    c.skip_targets_in_queued_view = false;
    ViewSelector off(c, ValuationRegistry::instance().create("distance-to-cam", {7, {}, {}}));
    EXPECT_EQ(selected(off, frontier, false),
              std::pair(UpdateStatus::kSelected, frontier[0].centroid_W));
  }
  {
    // A wall in front of the near target: the camera will not see it, so it is not skipped
    // (and the visibility filter rejects its poses; the far one is chosen either way).
    map.obstacles.push_back({Vec3(0.5, -0.3, 0.7), Vec3(0.6, 0.3, 1.3)});
    ViewSelector s = make();
    s.update(input(frontier, false, &camera));
    EXPECT_EQ(s.stats().targets_in_queued_view, 0u);
  }
}

TEST_F(ViewSelectorTest, SeenTargetIsDroppedAndAReachedUnmeasurableBinIsSkipped) {
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(1, 2, 2)};
  const std::vector<FrontierTriangle> frontier = {{Vec3(1.0, 0, 1.0), -Vec3::UnitX(), 1e-3}};
  ViewSelector s = make();
  ASSERT_EQ(s.update(input(frontier)).status, UpdateStatus::kSelected);
  // The robot reaches the viewing pose but the surface returns nothing: twice, then the bin
  // is exhausted (n = 2) and the run ends instead of looping.
  for (int round = 0; round < 2; ++round) {
    start = s.current_target()->goal;
    EXPECT_EQ(s.update(input(frontier, false)).status, UpdateStatus::kWaiting);
    const UpdateResult r = s.update(input(frontier, true));
    if (round == 0) {
      EXPECT_EQ(r.status, UpdateStatus::kSelected);
    } else {
      EXPECT_EQ(r.status, UpdateStatus::kNoPlannableFrontier);
    }
  }
  EXPECT_EQ(s.stats().targets_unmeasurable, 2u);
  EXPECT_GT(s.stats().rejected.measurability, 0u);
  // Once the space behind the target is seen, it counts as seen.
  map.known = Aabb{Vec3(-2, -2, 0), Vec3(2, 2, 2)};
  EXPECT_TRUE(ViewSelector::target_seen(
      map, ViewTarget{frontier[0].centroid_W, frontier[0].normal_W, 0, 0}));
}

TEST_F(ViewSelectorTest, RandomFrontierIsSeededAndOrderIndependent) {
  RandomFrontierValuation a(5), b(5), c(6);
  std::vector<ViewTarget> targets = {{Vec3(0, 0, 1), Vec3::UnitX(), 0, 0},
                                     {Vec3(1, 0, 1), Vec3::UnitX(), 0, 1}};
  std::vector<CandidatePose> candidates;
  std::vector<std::uint32_t> begin = {0, 0, 0};
  std::vector<double> va(2), vb(2), vc(2);
  const ValuationInput in{map,   targets, candidates, begin, Isometry3::Identity(),
                          robot, nullptr, nullptr};
  a.evaluate(in, va);
  c.evaluate(in, vc);
  std::swap(targets[0], targets[1]);
  b.evaluate(in, vb);
  EXPECT_EQ(va[0], vb[1]);
  EXPECT_EQ(va[1], vb[0]);
  EXPECT_NE(va[0], vc[0]);
  for (double v : va) EXPECT_TRUE(v >= 0.0 && v < 1.0);
}

// An arm's joint path to a pose can be much longer than the pose distance: of the target's poses
// that pass every filter, the one selected has the shortest camera path from the start (the
// order is best first by path_length, the view distance bounding it from below).
TEST_F(ViewSelectorTest, AnArmGoesToThePoseWithTheShortestCameraPath) {
  robot::SerialArmConfig c;
  c.T_W_base = make_pose(Vec3(0, 0, 0.346), Vec3::Zero());
  const auto arm = robot::SerialArm::from_urdf(
      std::filesystem::path(VANTAGE_SOURCE_DIR) / "config" / "robots" / "wam7.urdf", "camera", c);
  map.known = Aabb{Vec3(-2, -2, -0.1), Vec3(1.3, 2, 2)};  // unseen beyond x = 1.3
  map.voxel_m = 0.04;
  const std::vector<FrontierTriangle> frontier = {{Vec3(1.3, 0.3, 0.5), -Vec3::UnitX(), 1e-3}};
  const robot::Configuration arm_start =
      (robot::Configuration(7) << 1.2, -0.3, 0.0, 1.8, 0.0, 0.8, 0.0).finished();
  ViewSelector s = make();
  const UpdateResult r = s.update({map, frontier, *arm, arm_start, 10.0, false, nullptr, nullptr});
  ASSERT_EQ(r.status, UpdateStatus::kSelected);
  ASSERT_TRUE(r.plan.has_value());
  const double selected = arm->path_length(arm_start, r.plan->goal);

  // Every pose of the target whose IK solution is free and has a free joint path: none shorter.
  std::vector<CandidatePose> poses;
  s.suggest_viewing_poses(ViewTarget{frontier[0].centroid_W, frontier[0].normal_W, 1e-3}, 0,
                          arm->camera_pose(arm_start), poses);
  std::vector<robot::CollisionSphere> scratch;
  int feasible = 0, nearer_by_pose_distance = 0;
  const double selected_pose_distance =
      pose_distance_me(arm->camera_pose(arm_start), arm->camera_pose(r.plan->goal));
  for (const CandidatePose& pose : poses) {
    const auto q = arm->configuration_for_camera_pose(pose.T_W_C, arm_start);
    if (!q || !InterpolationPlanner::is_collision_free(*arm, map, *q, scratch)) continue;
    int checks = 0;
    if (InterpolationPlanner::check_motion(*arm, map, arm_start, *q, 1.0, scratch, checks) !=
        PlanStatus::kSuccess) {
      continue;
    }
    ++feasible;
    EXPECT_GE(arm->path_length(arm_start, *q), selected - 1e-9);
    nearer_by_pose_distance +=
        pose_distance_me(arm->camera_pose(arm_start), pose.T_W_C) < selected_pose_distance;
  }
  EXPECT_GE(feasible, 3);
  // The nearest pose by eq. 1 alone (the order before) would have been another one.
  EXPECT_GT(nearer_by_pose_distance, 0);
}

TEST_F(ViewSelectorTest, UnknownValuationNamesTheChoices) {
  try {
    (void)ValuationRegistry::instance().create("nope", {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("distance-to-cam"), std::string::npos);
  }
}

TEST_F(ViewSelectorTest, CheckNameThrowsWhatCreateThrows) {
  const ValuationRegistry& registry = ValuationRegistry::instance();
  EXPECT_NO_THROW(registry.check_name("distance-to-cam"));
  std::string created, checked;
  try {
    (void)registry.create("nope", {});
  } catch (const std::invalid_argument& e) {
    created = e.what();
  }
  try {
    registry.check_name("nope");
  } catch (const std::invalid_argument& e) {
    checked = e.what();
  }
  EXPECT_FALSE(checked.empty());
  EXPECT_EQ(created, checked);
}

}  // namespace
}  // namespace vantage::view_selection
