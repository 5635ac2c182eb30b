// INFO-GAIN (paper §7.1, eq. 2): the labeled mesh (surface + frontier triangles) is rendered with
// Embree from suggested poses X; N(X) counts the pixels whose first hit is a frontier triangle at
// a z-depth inside the camera's range (a pixel that would look into unseen space), and
// U_ig(X) = N(X) / max N over the poses evaluated in the update (0 for all when none sees
// frontier). A target's value is the best U_ig of its candidates.
//
// The image is the run's camera scaled to width_px x height_px (same field of view; 160 x 120 by
// default).
//
// Which poses are evaluated: a room-sized map has thousands of targets and ~10^5 suggested poses
// per update, ~10^9 rays at 160 x 120 (the paper's 25-48 s per update). As the paper suggests
// (§7.1: "made faster by greatly limiting the number of options for next viewpoint"), an update
// evaluates at most max_renders poses: targets are taken in increasing pose distance (eq. 1) of
// their nearest candidate, each with all its candidates (so each evaluated target's value is
// exact), until the budget is spent; the other targets are not scored and get 0 (view selection
// tries them after the scored ones). max_renders = 0 evaluates every candidate. With
// feasible_only, candidates that fail static reachability or the robot's collision check (which
// view selection would reject before planning) are not rendered and do not count.
//
// Cost control that changes no value: the Embree scene is rebuilt only when the mesh changed
// (compared with the scene's buffers); a target's candidates are rendered one after another, each
// row by row, and a render stops once its remaining pixels could not lift it above the best count
// of its target; targets are rendered in parallel (TBB), 4 x 4 pixels per Embree packet. Rays are
// cast only in the packets that the bounding sphere of some frontier triangles (grouped in 0.1 m
// cells) projects into: no other pixel can have a frontier first hit.
//
// Thread safety: an instance is used by one thread at a time (it parallelizes internally);
// frontier_pixels() is const and may run concurrently after best_per_target().
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "vantage/common/ray_caster.hpp"
#include "vantage/view_selection/valuation.hpp"

namespace vantage::view_selection {

class InfoGainValuation final : public Valuation {
 public:
  static constexpr std::uint32_t kNoCandidate = std::numeric_limits<std::uint32_t>::max();

  // Throws std::invalid_argument for a non-positive image size or invalid camera.
  InfoGainValuation(const CameraIntrinsics& camera, InfoGainOptions options = {});

  std::string_view name() const override { return "info-gain"; }
  // Throws std::invalid_argument without input.mesh, or without input.plan_start when
  // feasible_only.
  void evaluate(const ValuationInput& input, std::span<double> values) override;

  // The largest N(X) among a target's candidates flagged in `render` and the first candidate
  // that has it (kNoCandidate and 0 when none is flagged). Brings the scene up to input.mesh.
  struct TargetBest {
    std::uint32_t pixels = 0;
    std::uint32_t candidate = kNoCandidate;
  };
  void best_per_target(const ValuationInput& input, std::span<const std::uint8_t> render,
                       std::vector<TargetBest>& best);
  // Flags for rendering the candidates of the targets in `order`, target after target, until
  // max_renders candidates are flagged (a target is taken whole); `renderable(c)` says whether
  // candidate c may be rendered. Returns the number of targets taken.
  template <class Renderable>
  std::size_t take_targets(const ValuationInput& input, std::span<const std::uint32_t> order,
                           Renderable&& renderable, std::vector<std::uint8_t>& render) const {
    render.assign(input.candidates.size(), 0);
    std::size_t flagged = 0, taken = 0;
    for (const std::uint32_t t : order) {
      if (options_.max_renders > 0 && flagged >= static_cast<std::size_t>(options_.max_renders)) {
        break;
      }
      ++taken;
      for (std::uint32_t c = input.candidate_begin[t]; c < input.candidate_begin[t + 1]; ++c) {
        if (!renderable(c)) continue;
        render[c] = 1;
        ++flagged;
      }
    }
    return taken;
  }
  // N of the view from T_W_C (optical frame) in the scene of the last best_per_target(): exact
  // when it exceeds need_more_than; otherwise some count <= need_more_than (the render stopped
  // once it could not exceed it).
  std::int64_t frontier_pixels(const Isometry3& T_W_C, std::int64_t need_more_than = -1) const;

  const CameraIntrinsics& render_camera() const { return camera_; }
  const InfoGainOptions& options() const { return options_; }
  // Rays cast and scene builds since construction (for performance reports).
  std::uint64_t rays() const { return rays_.load(std::memory_order_relaxed); }
  std::uint64_t scene_builds() const { return scene_builds_; }

 private:
  static constexpr int kTile = 4;                // pixels per side of an Embree packet
  static constexpr float kFrontierCellM = 0.1f;  // grouping of frontier triangles for culling
  struct FrontierSphere {
    Eigen::Vector3f center_W;
    float radius_m;
  };
  void sync_scene(const mapping::LabeledMesh& mesh);
  // Flags the kTile x kTile tiles of the render that a frontier sphere in range projects into
  // (conservatively); returns the number of pixels in them.
  std::int64_t mark_frontier_tiles(const Isometry3& T_W_C, int tiles_x, int tiles_y,
                                   std::vector<std::uint8_t>& tiles) const;

  CameraIntrinsics camera_;  // the run's camera scaled to the render size
  InfoGainOptions options_;
  RayCaster caster_;
  std::vector<std::uint8_t> frontier_;  // per triangle of the scene
  // Spheres that hold every frontier triangle, one per kFrontierCellM cell.
  std::vector<FrontierSphere> frontier_spheres_;
  std::size_t frontier_count_ = 0;
  std::uint64_t scene_builds_ = 0;
  mutable std::atomic<std::uint64_t> rays_{0};
  // Scratch.
  std::vector<std::uint8_t> render_;
  std::vector<TargetBest> best_;
  std::vector<double> nearest_me_;  // per target: pose distance of its nearest candidate
  std::vector<std::uint32_t> order_;
  std::vector<robot::CollisionSphere> spheres_;
};

}  // namespace vantage::view_selection
