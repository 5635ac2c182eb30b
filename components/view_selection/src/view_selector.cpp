#include "vantage/view_selection/view_selector.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>

namespace vantage::view_selection {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Accumulates the wall time of a scope into a field of UpdateTiming.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& sink) : sink_(sink), start_(Clock::now()) {}
  ~ScopedTimer() { sink_ += seconds_since(start_); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& sink_;
  Clock::time_point start_;
};

// Index 0..5 of the dominant axis direction of a unit vector (+x, -x, +y, -y, +z, -z).
int direction_bin(const Vec3& n) {
  int axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return 2 * axis + (n[axis] < 0.0 ? 1 : 0);
}

// cos of the largest angle between a look-from-here view ray (reversed) and the target normal:
// slightly beyond 90 deg, because the sides of the frustum seen from where the camera stands
// are frontier whose normals are perpendicular to the rays, and turning toward them is exactly
// what reveals the space behind (the only motion possible inside the initial carve).
constexpr double kMinLookIncidenceCos = -0.2;

}  // namespace

std::string_view to_string(UpdateStatus status) {
  switch (status) {
    case UpdateStatus::kContinued:
      return "continued";
    case UpdateStatus::kSelected:
      return "selected";
    case UpdateStatus::kWaiting:
      return "waiting";
    case UpdateStatus::kNoFrontier:
      return "no frontier left";
    case UpdateStatus::kNoPlannableFrontier:
      return "no frontier that can be planned to";
    case UpdateStatus::kNoValuableTarget:
      return "no target above the minimum value";
  }
  return "unknown";
}

void ViewSelectionConfig::read(YamlReader& r) {
  r.read("target_min_spacing_m", target_min_spacing_m, Range::positive());
  r.read("target_min_area_m2", target_min_area_m2, Range::non_negative());
  r.read("standoffs_m", standoffs_m, Range::positive());
  r.read("tilts_rad", tilts_rad, Range{0.0, 1.5});
  r.read("tilt_azimuths", tilt_azimuths, Range{1, 64});
  r.read("max_selections_per_bin", max_selections_per_bin, Range{1, 1000});
  r.read("max_plans_per_target", max_plans_per_target, Range{0, 1000});
  r.read("measurability_bin_m", measurability_bin_m, Range::positive());
  r.read("min_target_value", min_target_value, Range::non_negative());
  r.read("return_to_start_when_stuck", return_to_start_when_stuck);
  r.read("stop_when_objects_complete", stop_when_objects_complete);
  r.read("near_changed_distance_m", near_changed_distance_m, Range::positive());
  r.read("skip_targets_in_queued_view", skip_targets_in_queued_view);
  r.read("queued_view_margin", queued_view_margin, Range{0.0, 0.45});
  r.read("frontier_on_bounds_before_ending", frontier_on_bounds_before_ending);
  r.read("look_from_here", look_from_here);
  r.read("look_from_here_only_when_stuck", look_from_here_only_when_stuck);
  r.read("look_from_here_min_m", look_from_here_min_m, Range::non_negative());
  r.read("look_from_here_max_m", look_from_here_max_m, Range::positive());
  r.read("look_from_here_min_off_axis_rad", look_from_here_min_off_axis_rad, Range{0.0, 3.2});
  if (auto section = r.optional_child("path_planner")) path_planner.read(*section);
  if (standoffs_m.empty()) r.fail("standoffs_m", "at least one standoff distance");
  if (tilts_rad.empty()) r.fail("tilts_rad", "at least one tilt (0 looks along the normal)");
  r.finish();
}

void ViewSelectionConfig::validate() const {
  auto check = [](bool ok, const char* field, const char* expected) {
    if (!ok) {
      throw std::invalid_argument(std::string("view_selection.") + field + ": expected " +
                                  expected);
    }
  };
  check(target_min_spacing_m > 0, "target_min_spacing_m", "a positive spacing in m");
  check(target_min_area_m2 >= 0, "target_min_area_m2", "an area >= 0 m^2");
  check(!standoffs_m.empty() &&
            std::all_of(standoffs_m.begin(), standoffs_m.end(), [](double d) { return d > 0; }),
        "standoffs_m", "a non-empty list of positive distances in m");
  check(!tilts_rad.empty() && std::all_of(tilts_rad.begin(), tilts_rad.end(),
                                          [](double t) { return t >= 0 && t <= 1.5; }),
        "tilts_rad", "a non-empty list of angles in [0, 1.5] rad");
  check(tilt_azimuths >= 1, "tilt_azimuths", "an integer >= 1");
  check(max_selections_per_bin >= 1, "max_selections_per_bin", "an integer >= 1");
  check(max_plans_per_target >= 0, "max_plans_per_target", "an integer >= 0");
  check(measurability_bin_m > 0, "measurability_bin_m", "a positive size in m");
  check(min_target_value >= 0, "min_target_value", "a value >= 0");
  check(queued_view_margin >= 0 && queued_view_margin <= 0.45, "queued_view_margin",
        "a fraction of the image in [0, 0.45]");
  path_planner.validate();
}

ViewSelector::ViewSelector(ViewSelectionConfig config, std::unique_ptr<Valuation> valuation)
    : config_(std::move(config)),
      valuation_(std::move(valuation)),
      path_planner_(make_path_planner(config_.path_planner)) {
  config_.validate();
  if (!valuation_) throw std::invalid_argument("view selection: a valuation is required");
  for (const double tilt : config_.tilts_rad) {
    tilt_cos_sin_.emplace_back(std::cos(tilt), tilt == 0.0 ? 0.0 : std::sin(tilt));
  }
  for (int k = 0; k < config_.tilt_azimuths; ++k) {
    const double phi = 2.0 * M_PI * k / config_.tilt_azimuths;
    azimuth_cos_sin_.emplace_back(std::cos(phi), std::sin(phi));
  }
}

std::optional<CandidatePose> ViewSelector::look_from_here_pose(const ViewTarget& target,
                                                               std::uint32_t target_index,
                                                               const Isometry3& T_W_C_here) const {
  if (!config_.look_from_here) return std::nullopt;
  const Vec3 here_W = T_W_C_here.translation();
  const Vec3 to_target = target.position_W - here_W;
  const double d = to_target.norm();
  // Not from behind the frontier.
  // A target well inside the current view lies on an occlusion boundary, which is a ray
  // surface through the camera: no rotation from here can see behind it.
  const double off_axis =
      std::acos(std::clamp(T_W_C_here.linear().col(2).dot(to_target) / d, -1.0, 1.0));
  if (!(d >= config_.look_from_here_min_m && d <= config_.look_from_here_max_m &&
        -to_target.dot(target.normal_W.normalized()) >= kMinLookIncidenceCos * d &&
        off_axis >= config_.look_from_here_min_off_axis_rad)) {
    return std::nullopt;
  }
  CandidatePose c;
  c.target = target_index;
  c.T_W_C.linear() = look_rotation_optical(to_target);
  c.T_W_C.translation() = here_W;
  c.from_here = true;
  return c;
}

void ViewSelector::suggest_viewing_poses(const ViewTarget& target, std::uint32_t target_index,
                                         const Isometry3& T_W_C_here,
                                         std::vector<CandidatePose>& out) const {
  const Vec3 n = target.normal_W.normalized();
  if (!config_.look_from_here_only_when_stuck) {
    if (auto c = look_from_here_pose(target, target_index, T_W_C_here)) out.push_back(*c);
  }
  // An orthonormal pair perpendicular to the normal, for tilted view directions.
  const Vec3 helper = std::abs(n.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 u = n.cross(helper).normalized();
  const Vec3 v = n.cross(u);
  // View directions around the normal, from the precomputed (cos, sin) of tilts and azimuths.
  directions_.clear();
  for (const auto& [ct, st] : tilt_cos_sin_) {
    if (st == 0.0) {
      directions_.push_back(n);
      continue;
    }
    for (const auto& [ca, sa] : azimuth_cos_sin_)
      directions_.push_back(ct * n + st * (ca * u + sa * v));
  }
  // One rotation per direction, shared by its standoffs (the poses keep their order).
  rotations_.clear();
  for (const Vec3& dir : directions_) rotations_.push_back(look_rotation_optical(-dir));
  for (const double standoff : config_.standoffs_m) {
    for (std::size_t d = 0; d < directions_.size(); ++d) {
      CandidatePose c;
      c.target = target_index;
      c.T_W_C.linear() = rotations_[d];
      c.T_W_C.translation() = target.position_W + standoff * directions_[d];
      out.push_back(c);
    }
  }
}

bool ViewSelector::target_seen(const MapQueries& map, const ViewTarget& target) {
  return !map.is_unseen(target.position_W - 0.5 * map.voxel_size_m() * target.normal_W) &&
         !map.is_unmeasured_surface(target.position_W, target.normal_W);
}

bool ViewSelector::target_in_view(const MapQueries& map, const CameraIntrinsics& camera,
                                  const Isometry3& T_W_C, const Isometry3& T_C_W,
                                  const ViewTarget& target) const {
  const Vec3 p_C = T_C_W * target.position_W;
  if (p_C.z() < camera.min_range_m || p_C.z() > camera.max_range_m) return false;
  const Eigen::Vector2d uv = camera.project(p_C);
  const double mu = config_.queued_view_margin * camera.width_px;
  const double mv = config_.queued_view_margin * camera.height_px;
  if (uv.x() < mu || uv.x() > camera.width_px - 1 - mu || uv.y() < mv ||
      uv.y() > camera.height_px - 1 - mv) {
    return false;
  }
  const Vec3& cam_W = T_W_C.translation();
  if ((cam_W - target.position_W).dot(target.normal_W) <= 0.0) return false;
  return map.is_segment_free(cam_W, target.position_W + 0.5 * map.voxel_size_m() * target.normal_W);
}

std::uint64_t ViewSelector::bin_of(const ViewTarget& target) const {
  const double inv = 1.0 / config_.measurability_bin_m;
  auto q = [&](double x) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x * inv)) + (1 << 20)) &
           0x1FFFFF;
  };
  return (q(target.position_W.x()) << 43) ^ (q(target.position_W.y()) << 22) ^
         (q(target.position_W.z()) << 1) ^
         (static_cast<std::uint64_t>(direction_bin(target.normal_W)) << 61);
}

std::optional<Plan> ViewSelector::try_plan(const UpdateInput& input,
                                           const robot::Configuration& leg_goal,
                                           const robot::Configuration& goal, bool check_to_goal,
                                           UpdateTiming& timing,
                                           std::vector<robot::Configuration>& via) {
  ScopedTimer timer(timing.planning_s);
  ++stats_.plans_tried;
  const PlanResult r =
      planner_.plan({input.plan_start, leg_goal, input.max_plan_length_me, check_to_goal},
                    input.robot, input.map);
  if (r.status == PlanStatus::kSuccess) {
    ++stats_.plans_succeeded;
    return r.plan;
  }
  if (!config_.path_planner.enabled || r.status == PlanStatus::kInvalidConfiguration) {
    return std::nullopt;
  }
  PathResult path = path_planner_->plan(input.plan_start, goal, input.robot, input.map);
  if (path.status != PathStatus::kFound) {
    ++(path.status == PathStatus::kGaveUp ? stats_.paths_gave_up : stats_.paths_not_found);
    return std::nullopt;
  }
  // The legs were checked by the path planner; the first is planned (and truncated) as usual.
  const PlanResult leg =
      planner_.plan({input.plan_start, path.waypoints.front(), input.max_plan_length_me, false},
                    input.robot, input.map);
  if (leg.status != PlanStatus::kSuccess) return std::nullopt;
  via.assign(path.waypoints.begin(), path.waypoints.end() - 1);
  ++stats_.plans_succeeded;
  ++stats_.plans_via_path;
  return leg.plan;
}

void ViewSelector::reset() {
  target_.reset();
  start_.reset();
  returned_to_start_ = false;
  selections_per_bin_.clear();
  stats_ = {};
}

UpdateResult ViewSelector::update(const UpdateInput& input) {
  const auto t0 = Clock::now();
  ++stats_.updates;
  path_planner_->forget_map();  // a new snapshot, or the same one: validity is cheap to redo
  UpdateResult result;
  if (!start_) start_ = input.plan_start;
  if (target_) {
    // Rechecking (paper §5): drop a target that became seen, or that the robot reached without
    // measuring it (a surface that returns no depth).
    if (!target_->to_start && target_seen(input.map, target_->target)) {
      ++stats_.targets_seen;
      target_.reset();
    } else if (input.robot.distance(input.plan_start, target_->goal) < 1e-9) {
      // Reached: a return to the start is over (select again once the map shows the view from
      // there); a view target was not measured from its pose.
      const bool view_target = !target_->to_start;
      if (!view_target) target_.reset();
      if (!input.settled_and_observed) {
        result.status = UpdateStatus::kWaiting;
        result.timing.total_s = seconds_since(t0);
        return result;
      }
      if (view_target) {
        ++stats_.targets_unmeasurable;
        target_.reset();
      }
    } else {
      // Waypoints the queued plans have reached are done.
      std::vector<robot::Configuration>& via = target_->via;
      while (!via.empty() && input.robot.distance(input.plan_start, via.front()) < 1e-9) {
        via.erase(via.begin());
      }
      const robot::Configuration leg_goal = via.empty() ? target_->goal : via.front();
      if (auto plan = try_plan(input, leg_goal, target_->goal, false, result.timing, via)) {
        result.status = UpdateStatus::kContinued;
        result.plan = std::move(plan);
      } else {
        target_.reset();
      }
    }
  }
  if (!result.plan) result = select(input, std::move(result));
  result.timing.total_s = seconds_since(t0);
  return result;
}

UpdateResult ViewSelector::select(const UpdateInput& input, UpdateResult result) {
  UpdateTiming& timing = result.timing;
  if (input.view_targets != nullptr) {
    targets_.clear();  // the index's are used in place
  } else {
    ScopedTimer timer(timing.targets_s);
    targets_ = extract_view_targets(input.frontier, config_.target_min_spacing_m,
                                    config_.target_min_area_m2);
  }
  const std::vector<ViewTarget>& targets = input.view_targets ? *input.view_targets : targets_;
  result.view_target_count = targets.size();
  if (targets.empty()) {
    result.status = UpdateStatus::kNoFrontier;
    return result;
  }
  const Isometry3 T_W_C_start = input.robot.camera_pose(input.plan_start);
  // The targets in decreasing order of value (ties by index), with their poses in candidates_ at
  // candidate_range_[target]: every target suggested and valued at once, or, for a valuation
  // that values each target alone, lazily, best bound first (Valuation::values_targets_alone),
  // which tries the same targets in the same order.
  candidates_.clear();
  candidate_range_.assign(targets.size(), {0, 0});
  const bool lazy = valuation_->values_targets_alone();
  std::size_t next_in_order = 0;
  std::size_t lazily_suggested = 0;
  lazy_heap_.clear();
  if (!lazy) {
    {
      ScopedTimer timer(timing.suggestion_s);
      candidate_begin_.assign(1, 0);
      for (std::uint32_t i = 0; i < targets.size(); ++i) {
        suggest_viewing_poses(targets[i], i, T_W_C_start, candidates_);
        candidate_begin_.push_back(static_cast<std::uint32_t>(candidates_.size()));
        candidate_range_[i] = {candidate_begin_[i], candidate_begin_[i + 1]};
      }
      stats_.candidates_suggested += candidates_.size();
    }
    ScopedTimer timer(timing.valuation_s);
    values_.assign(targets.size(), 0.0);
    valuation_->evaluate({input.map, targets, candidates_, candidate_begin_, T_W_C_start,
                          input.robot, input.mesh, &input.plan_start, input.objects},
                         values_);
    order_.resize(targets.size());
    std::iota(order_.begin(), order_.end(), 0u);
    std::stable_sort(order_.begin(), order_.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return values_[a] > values_[b]; });
  } else {
    ScopedTimer timer(timing.valuation_s);
    // Every pose of a target lies one standoff from it (a rotation in place, offered with the
    // others, at no distance): the camera's distance to the target less the longest standoff
    // bounds each pose's distance (eq. 1) from below; the margin absorbs rounding.
    const bool offers_here = config_.look_from_here && !config_.look_from_here_only_when_stuck;
    const double standoff =
        *std::max_element(config_.standoffs_m.begin(), config_.standoffs_m.end());
    const ValuationInput all{input.map,  targets,           {},
                             {},         T_W_C_start,       input.robot,
                             input.mesh, &input.plan_start, input.objects};
    for (std::uint32_t i = 0; i < targets.size(); ++i) {
      const double d =
          offers_here ? 0.0
                      : std::max(0.0, (targets[i].position_W - T_W_C_start.translation()).norm() -
                                          standoff - 1e-9);
      lazy_heap_.push_back({valuation_->value_bound(all, i, d), i, false});
    }
    std::make_heap(lazy_heap_.begin(), lazy_heap_.end());
  }
  // The next target and its value; nullopt when none is left.
  const auto next_target = [&]() -> std::optional<std::pair<std::uint32_t, double>> {
    if (!lazy) {
      if (next_in_order == order_.size()) return std::nullopt;
      const std::uint32_t ti = order_[next_in_order++];
      return std::pair(ti, values_[ti]);
    }
    while (!lazy_heap_.empty()) {
      std::pop_heap(lazy_heap_.begin(), lazy_heap_.end());
      const LazyEntry top = lazy_heap_.back();
      lazy_heap_.pop_back();
      if (top.exact) return std::pair(top.target, top.value);
      const std::uint32_t ti = top.target;
      const std::uint32_t first = static_cast<std::uint32_t>(candidates_.size());
      {
        ScopedTimer timer(timing.suggestion_s);
        suggest_viewing_poses(targets[ti], ti, T_W_C_start, candidates_);
      }
      const std::uint32_t last = static_cast<std::uint32_t>(candidates_.size());
      candidate_range_[ti] = {first, last};
      lazily_suggested += last - first;
      ScopedTimer timer(timing.valuation_s);
      const std::array<std::uint32_t, 2> begin{0, last - first};
      const double value = valuation_->value_of(
          {input.map, std::span(&targets[ti], 1),
           std::span<const CandidatePose>(candidates_).subspan(first, last - first), begin,
           T_W_C_start, input.robot, input.mesh, &input.plan_start, input.objects},
          0);
      lazy_heap_.push_back({value, ti, true});
      std::push_heap(lazy_heap_.begin(), lazy_heap_.end());
    }
    return std::nullopt;
  };
  // The lazily valued candidates count as one evaluation of the update, however it ends.
  struct CountAtExit {
    Valuation& valuation;
    const bool& lazy;
    const std::size_t& candidates;
    std::uint64_t& suggested;
    ~CountAtExit() {
      if (!lazy) return;
      suggested += candidates;
      valuation.count_lazy_evaluation(candidates, candidates);
    }
  } count_at_exit{*valuation_, lazy, lazily_suggested, stats_.candidates_suggested};

  auto next = next_target();
  if (!next || next->second < config_.min_target_value) {
    result.status = UpdateStatus::kNoValuableTarget;
    return result;
  }

  // Targets the queued motion will measure are skipped until the map shows that view.
  const bool skip_in_view =
      config_.skip_targets_in_queued_view && input.camera != nullptr && !input.settled_and_observed;
  const Isometry3 T_C_W_start = T_W_C_start.inverse();
  bool skipped_in_view = false;
  for (; next && next->second >= config_.min_target_value; next = next_target()) {
    const std::uint32_t ti = next->first;
    const ViewTarget& target = targets[ti];
    if (skip_in_view) {
      ScopedTimer timer(timing.visibility_s);
      if (target_in_view(input.map, *input.camera, T_W_C_start, T_C_W_start, target)) {
        ++stats_.targets_in_queued_view;
        skipped_in_view = true;
        continue;
      }
    }
    ++stats_.targets_tried;
    const std::uint64_t bin = bin_of(target);
    const auto bin_it = selections_per_bin_.find(bin);
    const bool bin_exhausted =
        bin_it != selections_per_bin_.end() && bin_it->second >= config_.max_selections_per_bin;
    // A surface never measured from its free side: what lies behind it is known (the band of
    // a surface seen from elsewhere), so only the line of sight to its free side counts.
    const bool unmeasured = input.map.is_unmeasured_surface(target.position_W, target.normal_W);
    int plans_for_target = 0;
    const auto may_plan = [&] {
      return config_.max_plans_per_target == 0 || plans_for_target < config_.max_plans_per_target;
    };
    // Filters and planning for one reachable pose q (alg. 1's inner loop); true when selected.
    const auto try_candidate = [&](const CandidatePose& candidate, const robot::Configuration& q) {
      if (!may_plan()) return false;
      bool free = false;
      {
        ScopedTimer timer(timing.collision_s);
        free = InterpolationPlanner::is_collision_free(input.robot, input.map, q, spheres_);
      }
      if (!free) {
        ++stats_.rejected.collision;
        return false;
      }
      bool visible = false;
      {
        ScopedTimer timer(timing.visibility_s);
        // No seen surface may hide what lies just behind the frontier point (a view along an
        // occlusion boundary sees nothing new). A pose away from here also needs a clear line
        // of sight to the free side of the point; a rotation in place looks at the frontier
        // edge-on (the sides of the last frustum), where the voxelized free side is no
        // straight line of sight.
        const double vs = input.map.voxel_size_m();
        const Vec3& cam = candidate.T_W_C.translation();
        const Vec3 free_side = target.position_W + 0.5 * vs * target.normal_W;
        visible =
            unmeasured
                ? input.map.is_segment_free(cam, free_side)
                : input.map.cast_segment(cam, target.position_W - 1.5 * vs * target.normal_W) !=
                          SegmentHit::kSurface &&
                      (candidate.from_here || input.map.is_segment_free(cam, free_side));
      }
      if (!visible) {
        ++stats_.rejected.visibility;
        return false;
      }
      if (bin_exhausted) {
        ScopedTimer timer(timing.measurability_s);
        ++stats_.rejected.measurability;
        return false;
      }
      ++plans_for_target;
      via_.clear();
      auto plan = try_plan(input, q, q, true, timing, via_);
      if (!plan) return false;
      target_ = CurrentTarget{target, q, bin, via_};
      returned_to_start_ = false;
      ++selections_per_bin_[bin];
      ++stats_.view_targets;
      result.status = UpdateStatus::kSelected;
      result.plan = std::move(plan);
      return true;
    };
    // Best first by the camera's path to each pose (path_length from the plan start), computed
    // lazily: a pose's view distance (roll free) bounds its path from below, so IK runs only for
    // poses that could still be nearer than every pose solved so far.
    const auto solve = [&](const CandidatePose& candidate) {
      ScopedTimer timer(timing.reachability_s);
      auto q = input.robot.configuration_for_camera_pose(candidate.T_W_C, input.plan_start);
      if (!q) ++stats_.rejected.reachability;
      return q;
    };
    best_first_.clear();
    solved_.clear();
    for (std::uint32_t c = candidate_range_[ti].first; c < candidate_range_[ti].second; ++c) {
      best_first_.push_back({view_distance_me(T_W_C_start, candidates_[c].T_W_C), c, -1});
    }
    std::make_heap(best_first_.begin(), best_first_.end(), std::greater<>{});
    while (!best_first_.empty() && may_plan()) {
      std::pop_heap(best_first_.begin(), best_first_.end(), std::greater<>{});
      const CandidateOrder next = best_first_.back();
      best_first_.pop_back();
      if (next.solution >= 0) {
        if (try_candidate(candidates_[next.candidate],
                          solved_[static_cast<std::size_t>(next.solution)])) {
          return result;
        }
        continue;
      }
      auto q = solve(candidates_[next.candidate]);
      if (!q) continue;
      const double length = input.robot.path_length(input.plan_start, *q);
      solved_.push_back(std::move(*q));
      best_first_.push_back({length, next.candidate, static_cast<int>(solved_.size()) - 1});
      std::push_heap(best_first_.begin(), best_first_.end(), std::greater<>{});
    }
    // Rotating in place toward the target, when nothing else of it can be planned to.
    if (config_.look_from_here_only_when_stuck) {
      const auto here = look_from_here_pose(target, ti, T_W_C_start);
      const auto q = here ? solve(*here) : std::nullopt;
      if (q && try_candidate(*here, *q)) {
        ++stats_.look_from_here_fallbacks;
        return result;
      }
    }
  }
  // Nothing else can be planned to, but the queued motion will change the map: not the end.
  result.status = skipped_in_view ? UpdateStatus::kWaiting : UpdateStatus::kNoPlannableFrontier;
  if (result.status == UpdateStatus::kNoPlannableFrontier && config_.return_to_start_when_stuck &&
      input.settled_and_observed && !returned_to_start_ && start_ &&
      input.robot.distance(input.plan_start, *start_) >= 1e-9) {
    via_.clear();
    if (auto plan = try_plan(input, *start_, *start_, true, timing, via_)) {
      target_ = CurrentTarget{ViewTarget{}, *start_, 0, via_, true};
      returned_to_start_ = true;
      ++stats_.returns_to_start;
      result.status = UpdateStatus::kSelected;
      result.plan = std::move(plan);
    }
  }
  return result;
}

}  // namespace vantage::view_selection
