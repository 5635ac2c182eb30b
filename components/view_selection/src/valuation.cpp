#include "vantage/view_selection/valuation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace vantage::view_selection {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t bits_of(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}

}  // namespace

void DistanceToCamValuation::evaluate(const ValuationInput& input, std::span<double> values) {
  for (std::size_t i = 0; i < input.targets.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::uint32_t c = input.candidate_begin[i]; c < input.candidate_begin[i + 1]; ++c) {
      best = std::min(best, pose_distance_me(input.T_W_C_start, input.candidates[c].T_W_C));
    }
    values[i] = std::isfinite(best) ? std::exp(-best) : 0.0;
  }
}

void RandomFrontierValuation::evaluate(const ValuationInput& input, std::span<double> values) {
  ++calls_;
  for (std::size_t i = 0; i < input.targets.size(); ++i) {
    const Vec3& p = input.targets[i].position_W;
    std::uint64_t h = splitmix64(seed_ ^ splitmix64(calls_));
    h = splitmix64(h ^ bits_of(p.x()));
    h = splitmix64(h ^ bits_of(p.y()));
    h = splitmix64(h ^ bits_of(p.z()));
    values[i] = static_cast<double>(h >> 11) * 0x1.0p-53;  // uniform in [0, 1)
  }
}

ValuationRegistry::ValuationRegistry() {
  add("distance-to-cam",
      [](const ValuationSetup&) { return std::make_unique<DistanceToCamValuation>(); });
  add("random-frontier", [](const ValuationSetup& setup) {
    return std::make_unique<RandomFrontierValuation>(setup.seed);
  });
}

ValuationRegistry& ValuationRegistry::instance() {
  static ValuationRegistry registry;
  return registry;
}

void ValuationRegistry::add(const std::string& name, ValuationFactory factory) {
  if (name.empty() || !factory) {
    throw std::invalid_argument("valuation registry: a name and a factory are required");
  }
  for (const auto& [n, f] : factories_) {
    if (n == name) throw std::invalid_argument("valuation '" + name + "' is already registered");
  }
  factories_.emplace_back(name, std::move(factory));
}

std::unique_ptr<Valuation> ValuationRegistry::create(const std::string& name,
                                                     const ValuationSetup& setup) const {
  for (const auto& [n, f] : factories_) {
    if (n == name) return f(setup);
  }
  check_name(name);  // throws: `name` is not registered
  return nullptr;
}

void ValuationRegistry::check_name(const std::string& name) const {
  for (const auto& [n, f] : factories_) {
    if (n == name) return;
  }
  std::string list;
  for (const auto& n : names()) list += (list.empty() ? "" : " | ") + n;
  throw std::invalid_argument("unknown valuation '" + name + "' (expected one of " + list + ")");
}

std::vector<std::string> ValuationRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [n, f] : factories_) out.push_back(n);
  return out;
}

}  // namespace vantage::view_selection
