#include "vantage/runtime/run_result.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vantage::runtime {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kStopped:
      return "stopped";
    case RunStatus::kDeadline:
      return "deadline";
    case RunStatus::kQuiescent:
      return "quiescent";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

int exit_code(const RunResult& result) noexcept {
  if (result.status == RunStatus::kFailed) return 1;
  if (result.status == RunStatus::kInterrupted) return 128 + result.signal;
  return 0;
}

std::string format_stats(const RunResult& result) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-20s %10s %10s %10s %10s %10s %9s %9s\n", "component", "steps",
                "busy", "mean_us", "p99_us", "max_us", "overruns", "drops");
  out += line;
  for (const ComponentStats& s : result.stats) {
    std::snprintf(line, sizeof line, "%-20s %10llu %10llu %10.2f %10.2f %10.2f %9llu %9llu\n",
                  s.name.c_str(), static_cast<unsigned long long>(s.steps),
                  static_cast<unsigned long long>(s.busy_steps), s.mean_step_s * 1e6,
                  s.p99_step_s * 1e6, s.max_step_s * 1e6,
                  static_cast<unsigned long long>(s.overruns),
                  static_cast<unsigned long long>(s.queue_drops));
    out += line;
  }
  return out;
}

DurationStats::DurationStats(std::size_t max_samples) {
  samples_.reserve(std::max<std::size_t>(1, max_samples));
}

void DurationStats::add(double duration_s) noexcept {
  ++count_;
  sum_s_ += duration_s;
  max_s_ = std::max(max_s_, duration_s);
  if (samples_.size() < samples_.capacity()) {
    samples_.push_back(duration_s);  // within reserved capacity: no allocation
  } else {
    samples_[next_] = duration_s;
    next_ = (next_ + 1) % samples_.size();
  }
}

double DurationStats::percentile_s(double q) const {
  if (samples_.empty()) return 0.0;
  std::vector<double> sorted = samples_;
  std::sort(sorted.begin(), sorted.end());
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size()));
  const std::size_t index = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return sorted[std::min(index, sorted.size() - 1)];
}

}  // namespace vantage::runtime
