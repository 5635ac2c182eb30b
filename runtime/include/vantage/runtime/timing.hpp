#pragma once
// Timing control (paper §5, §8): estimates of the mapping and planning step durations T_map and
// T_plan, and the plan-length limit of eq. 6.
//
// Thread safety: DurationEstimator is not thread-safe (owned by one component).
#include <cstdint>

namespace vantage::runtime {

// Estimate of a recurring duration: the configured prior until the first measurement, then an
// exponentially weighted moving average, estimate ← (1 − alpha)·estimate + alpha·measured.
class DurationEstimator {
 public:
  // prior_s: finite, > 0 (seconds). alpha: smoothing weight of a new measurement, in (0, 1].
  // Throws std::invalid_argument otherwise.
  explicit DurationEstimator(double prior_s, double alpha = 0.2);

  // Adds a measured duration in seconds. Non-finite or negative values are ignored and false is
  // returned (an expected outcome, not an error). Never allocates.
  bool add_measurement(double measured_s) noexcept;
  // Current estimate in seconds (> 0 as long as measurements are > 0).
  double estimate_s() const noexcept { return estimate_s_; }
  double prior_s() const noexcept { return prior_s_; }
  double alpha() const noexcept { return alpha_; }
  std::uint64_t measurements() const noexcept { return measurements_; }
  // Forgets the measurements; the estimate returns to the prior.
  void reset() noexcept;

 private:
  double prior_s_;
  double alpha_;
  double estimate_s_;
  std::uint64_t measurements_ = 0;
};

// Eq. 6: the longest plan (in distance units of D_map) that execution can follow while the
// next map update and plan are computed: D_planmax = T_plan · D_map / T_map.
// t_plan_s, t_map_s: finite, > 0 seconds; d_map: finite, >= 0 (e.g. metres travelled per map
// update). Throws std::invalid_argument otherwise.
double plan_length_limit(double t_plan_s, double t_map_s, double d_map);

}  // namespace vantage::runtime
