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
  double object_stats_rate_hz = 5.0;
  // true: a report wakes the hub thread when it sleeps with nothing pending (one futex wake per
  // burst of reports, paid on the reporting thread), so a sample is written as soon as the hub
  // thread runs, and an idle hub costs no CPU. false: report() never makes a syscall; the hub
  // polls every drain_period_s.
  bool wake_on_report = true;
  // Poll period of the hub thread, s, in [1e-5, 0.1]: always with wake_on_report == false
  // (bounds the time a sample waits between report() and the DDS write, plus any rate limit);
  // with wake_on_report == true only while a sample is held back by its rate limit.
  double drain_period_s = 0.0005;
  // CPU for the hub thread and the threads DDS starts (receive, delivery, timed events), -1: not
  // pinned. On a VM, waking a DDS thread on another idle vCPU can add milliseconds to a sample's
  // latency; one housekeeping CPU for the hub (and the subscriber, `vantage telemetry --cpu`)
  // avoids it. Component threads (the reporters) stay where they are.
  int cpu = -1;

  // Reads the keys of a `telemetry:` mapping (absent keys keep their defaults) and rejects
  // unknown keys. Throws ConfigError (one line, naming file, line and key) on a bad value.
  void read(YamlReader& reader);
};

}  // namespace vantage::telemetry
