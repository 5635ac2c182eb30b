// Valuation plugins (paper alg. 1, VALUATEFRONTIERTRIS): one interface, chosen by name in config.
// A valuation receives the map, its labeled mesh (surface + frontier triangles), the view
// targets, each target's suggested camera poses, the camera pose at the start of planning and
// the robot model, and returns one value per target;
// targets are tried in decreasing order of value. Built in: "random-frontier" and
// "distance-to-cam" (eq. 1). Users register their own with ValuationRegistry::add() before the
// run starts (docs/view_selection.md shows how).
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
#include "vantage/mapping/mesh.hpp"
#include "vantage/sim/robot_model.hpp"
#include "vantage/view_selection/map_queries.hpp"
#include "vantage/view_selection/view_target.hpp"

namespace vantage::view_selection {

// A suggested camera pose for a target, before filtering.
struct CandidatePose {
  Isometry3 T_W_C = Isometry3::Identity();  // optical frame
  std::uint32_t target = 0;                 // index into the target list
  bool from_here = false;  // a pure rotation at the planning start (look_from_here)
};

struct ValuationInput {
  const MapQueries& map;
  std::span<const ViewTarget> targets;
  // All suggested poses; those of target i are candidates[candidate_begin[i] ..
  // candidate_begin[i + 1]).
  std::span<const CandidatePose> candidates;
  std::span<const std::uint32_t> candidate_begin;
  Isometry3 T_W_C_start;  // camera pose at the start of planning (where queued plans end)
  const sim::RobotModel& robot;
  // The labeled mesh of the same map (world frame); nullptr when the caller has none (analytic
  // test maps). Valuations that need it throw std::invalid_argument without it.
  const mapping::LabeledMesh* mesh = nullptr;
};

class Valuation {
 public:
  virtual ~Valuation() = default;
  virtual std::string_view name() const = 0;
  // Writes values[i] for every target i (values.size() == targets.size()). Values must be
  // finite; targets with no candidate may get any value (they are skipped).
  virtual void evaluate(const ValuationInput& input, std::span<double> values) = 0;
};

// What a factory gets: the run's seed, so that randomized valuations are reproducible, and the
// sensor, for valuations that predict what a view would see.
struct ValuationSetup {
  std::uint64_t seed = 0;
  CameraIntrinsics camera;  // the depth camera of the run (range limits included)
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

// U = e^{-D_p(X)}: D_p the pose distance (eq. 1) from the planning start to the best candidate
// of the target.
class DistanceToCamValuation final : public Valuation {
 public:
  std::string_view name() const override { return "distance-to-cam"; }
  void evaluate(const ValuationInput& input, std::span<double> values) override;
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
