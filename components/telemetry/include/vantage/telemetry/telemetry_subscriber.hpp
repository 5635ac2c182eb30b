// TelemetrySubscriber: reads Vantage's telemetry topics from DDS (this process or another one).
// Used by `vantage telemetry`, the tests and the benchmark; any other DDS consumer can do the same
// from vantage.idl.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <variant>
#include <vector>

#include "vantage/telemetry/samples.hpp"

namespace vantage::telemetry {

enum class Topic : std::uint8_t {
  kCameraPose = 0,
  kMapStats = 1,
  kViewSelectionStats = 2,
  kComponentTiming = 3,
  kObjectStats = 4,
  kRunSummary = 5,
};
inline constexpr std::size_t kTopicCount = 6;

// Every topic, in enum order.
std::vector<Topic> all_topics();
// "vantage/camera_pose", ...
const char* topic_name(Topic topic);
// Accepts the full name ("vantage/map_stats") or the short one ("map_stats").
std::optional<Topic> parse_topic(std::string_view name);

// A received sample of any topic; the alternative's index is the Topic's value.
using AnySample = std::variant<CameraPoseSample, MapStatsSample, ViewSelectionStatsSample,
                               ComponentTimingSample, ObjectStatsSample, RunSummarySample>;
inline Topic topic_of(const AnySample& sample) {
  return static_cast<Topic>(sample.index());
}

class TelemetrySubscriber {
 public:
  // Creates a participant on domain_id and one reader per topic (readers of best-effort topics
  // keep the last 64 samples per instance; run_summary is read reliable and transient-local, so
  // a summary published before this subscriber existed is still received). Throws
  // std::runtime_error "telemetry: cannot start DDS (domain N): <reason>"; std::invalid_argument
  // for an empty topic list.
  explicit TelemetrySubscriber(int domain_id, std::vector<Topic> topics = all_topics());
  ~TelemetrySubscriber();
  TelemetrySubscriber(const TelemetrySubscriber&) = delete;
  TelemetrySubscriber& operator=(const TelemetrySubscriber&) = delete;

  // Waits up to timeout_s (>= 0) for data, then appends every sample available on the readers to
  // `out` (topic by topic, in arrival order within a topic). Returns the number appended (0 on
  // time-out). One thread at a time.
  std::size_t wait(std::vector<AnySample>& out, double timeout_s);

  // Number of writers currently matched on `topic` (0 for a topic not subscribed).
  std::size_t matched_writers(Topic topic) const;

 private:
  struct Dds;
  std::unique_ptr<Dds> dds_;
};

}  // namespace vantage::telemetry
