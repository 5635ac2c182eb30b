// The `telemetry.*` block of a run config.
#pragma once

#include "vantage/common/yaml_reader.hpp"

namespace vantage::telemetry {

struct TelemetryConfig {
  // false: the hub is a no-op sink and no DDS function is called at all.
  bool enabled = true;
  // DDS domain, 0 .. 232.
  int domain_id = 0;
  // Maximum publish rates per topic, Hz, in (0, 10000]. The hub keeps the newest sample of a topic
  // and writes it as soon as the topic's period has passed since its last write. The timing rate
  // applies to each component separately.
  double camera_pose_rate_hz = 30.0;
  double map_stats_rate_hz = 5.0;
  double view_selection_rate_hz = 5.0;
  double timing_rate_hz = 1.0;
  // How often the hub thread drains the report rings, s, in [1e-5, 0.1]. Bounds the latency a
  // sample spends between report() and the DDS write (plus any rate limit).
  double drain_period_s = 0.0005;

  // Reads the keys of a `telemetry:` mapping (absent keys keep their defaults) and rejects
  // unknown keys. Throws ConfigError (one line, naming file, line and key) on a bad value.
  void read(YamlReader& reader);
};

}  // namespace vantage::telemetry
