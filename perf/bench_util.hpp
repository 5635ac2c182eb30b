// Helpers shared by the benchmarks in perf/: wall-clock milliseconds, medians, and where the
// repository's files are, whether a benchmark runs from the repository root or a build directory.
#pragma once

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

namespace vantage::perf {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The median of v (0 when empty).
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The q-quantile of v, q in [0, 1], nearest rank (0 when empty).
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

// A file of the repository, e.g. "config/scenes/simenv1.yaml": relative to the working directory
// or up to two levels above it (build/release), else in the source tree the binary was built from.
inline std::filesystem::path source_file(const std::filesystem::path& relative) {
  for (const char* up : {".", "..", "../.."}) {
    const std::filesystem::path p = std::filesystem::path(up) / relative;
    if (std::filesystem::exists(p)) return p;
  }
#ifdef VANTAGE_SOURCE_DIR
  return std::filesystem::path(VANTAGE_SOURCE_DIR) / relative;
#else
  return relative;
#endif
}

}  // namespace vantage::perf
