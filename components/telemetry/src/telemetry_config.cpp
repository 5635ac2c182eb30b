#include "vantage/telemetry/telemetry_config.hpp"

#include "vantage/runtime/cpu_affinity.hpp"

namespace vantage::telemetry {

void TelemetryConfig::read(YamlReader& reader) {
  const Range rate{0.0, 10000.0, true};
  reader.read("enabled", enabled);
  reader.read("domain_id", domain_id, Range{0.0, 232.0});
  reader.read("camera_pose_rate_hz", camera_pose_rate_hz, rate);
  reader.read("map_stats_rate_hz", map_stats_rate_hz, rate);
  reader.read("view_selection_rate_hz", view_selection_rate_hz, rate);
  reader.read("timing_rate_hz", timing_rate_hz, rate);
  reader.read("object_stats_rate_hz", object_stats_rate_hz, rate);
  reader.read("wake_on_report", wake_on_report);
  reader.read("drain_period_s", drain_period_s, Range{1e-5, 0.1});
  reader.read("cpu", cpu, Range{-1.0, static_cast<double>(runtime::cpu_count() - 1)});
  reader.finish();
}

}  // namespace vantage::telemetry
