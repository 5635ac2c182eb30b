#include "vantage/runtime/timing.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vantage::runtime {

DurationEstimator::DurationEstimator(double prior_s, double alpha)
    : prior_s_(prior_s), alpha_(alpha), estimate_s_(prior_s) {
  if (!std::isfinite(prior_s) || prior_s <= 0.0) {
    throw std::invalid_argument("DurationEstimator: prior_s must be finite and > 0, got " +
                                std::to_string(prior_s));
  }
  if (!std::isfinite(alpha) || alpha <= 0.0 || alpha > 1.0) {
    throw std::invalid_argument("DurationEstimator: alpha must be in (0, 1], got " +
                                std::to_string(alpha));
  }
}

bool DurationEstimator::add_measurement(double measured_s) noexcept {
  if (!std::isfinite(measured_s) || measured_s < 0.0) return false;
  estimate_s_ = (1.0 - alpha_) * estimate_s_ + alpha_ * measured_s;
  ++measurements_;
  return true;
}

void DurationEstimator::reset() noexcept {
  estimate_s_ = prior_s_;
  measurements_ = 0;
}

double plan_length_limit(double t_plan_s, double t_map_s, double d_map) {
  if (!std::isfinite(t_plan_s) || t_plan_s <= 0.0) {
    throw std::invalid_argument("plan_length_limit: T_plan must be finite and > 0 s, got " +
                                std::to_string(t_plan_s));
  }
  if (!std::isfinite(t_map_s) || t_map_s <= 0.0) {
    throw std::invalid_argument("plan_length_limit: T_map must be finite and > 0 s, got " +
                                std::to_string(t_map_s));
  }
  if (!std::isfinite(d_map) || d_map < 0.0) {
    throw std::invalid_argument("plan_length_limit: D_map must be finite and >= 0, got " +
                                std::to_string(d_map));
  }
  return t_plan_s * d_map / t_map_s;
}

}  // namespace vantage::runtime
