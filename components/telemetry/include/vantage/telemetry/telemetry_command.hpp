// `vantage telemetry`: subscribe to Vantage's telemetry topics and print one line per sample.
//
//   vantage telemetry [--topic T]... [--format text|jsonl] [--count N] [--timeout S] [--domain D]
//
// Formats (one line per sample, fields in IDL order, names as in vantage.idl; RunSummary's names
// are the metrics.json keys):
//   text:  vantage/camera_pose stamp_s=0.5 iteration=3 x=0.1 ...
//   jsonl: {"topic":"vantage/camera_pose","stamp_s":0.5,"iteration":3,"x":0.1,...}
// Numbers are printed in the shortest form that reads back to the same double (exact
// round-trip); NaN and infinities print as null in jsonl, nan/inf in text.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "vantage/telemetry/telemetry_subscriber.hpp"

namespace vantage::telemetry {

// Exit codes of telemetry_command.
inline constexpr int kTelemetryExitOk = 0;
inline constexpr int kTelemetryExitDdsError = 1;  // DDS could not start
inline constexpr int kTelemetryExitUsage = 2;     // bad options
inline constexpr int kTelemetryExitTimeout = 3;   // time-out before `count` samples per topic

struct TelemetryCommandOptions {
  // Topics to subscribe to, full ("vantage/map_stats") or short ("map_stats") names; empty: all.
  std::vector<std::string> topics;
  std::string format = "text";  // "text" or "jsonl"
  // N > 0: exit 0 once N samples of *each* requested topic arrived (samples beyond N of a topic
  // that is already complete are still printed until the last topic completes). 0: no limit.
  std::uint64_t count = 0;
  // Seconds from start; 0: none. On time-out: exit 3 when count > 0 was not reached, exit 0 when
  // count == 0 (then the timeout is simply the duration of the recording).
  double timeout_s = 0.0;
  int domain_id = 0;  // DDS domain, 0 .. 232
  // CPU for this subscriber and DDS's threads (-1: not pinned); the same CPU as the publisher's
  // `telemetry.cpu` keeps the latency tail of cross-CPU wake-ups away (docs/telemetry.md).
  int cpu = -1;
};

// Runs the subscriber until done; prints samples to `out` (flushed after every line) and errors
// (one line each) to `err`. Returns one of the exit codes above. Never throws.
int telemetry_command(const TelemetryCommandOptions& options, std::ostream& out, std::ostream& err);

// One line (no newline) for a sample, as the command prints it.
std::string format_jsonl(const AnySample& sample);
std::string format_text(const AnySample& sample);

}  // namespace vantage::telemetry
