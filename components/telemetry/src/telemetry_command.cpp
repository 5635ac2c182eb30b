#include "vantage/telemetry/telemetry_command.hpp"

#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <exception>
#include <ostream>
#include <string_view>

#include "vantage/runtime/cpu_affinity.hpp"

namespace vantage::telemetry {

namespace {

// Calls f(key, value) for every field of a sample, in IDL order; value is double, uint64_t,
// int64_t, bool or std::string_view.
template <class F>
void for_each_field(const CameraPoseSample& s, F&& f) {
  f("stamp_s", s.stamp_s);
  f("iteration", s.iteration);
  f("x", s.x);
  f("y", s.y);
  f("z", s.z);
  f("qw", s.qw);
  f("qx", s.qx);
  f("qy", s.qy);
  f("qz", s.qz);
}

template <class F>
void for_each_field(const MapStatsSample& s, F&& f) {
  f("stamp_s", s.stamp_s);
  f("iteration", s.iteration);
  f("observed_voxels", s.observed_voxels);
  f("allocated_blocks", s.allocated_blocks);
  f("surface_triangles", s.surface_triangles);
  f("frontier_triangles", s.frontier_triangles);
  f("surface_coverage", s.surface_coverage);
  f("free_space_completeness", s.free_space_completeness);
}

template <class F>
void for_each_field(const ViewSelectionStatsSample& s, F&& f) {
  f("stamp_s", s.stamp_s);
  f("updates", s.updates);
  f("targets_tried", s.targets_tried);
  f("rejected_reachability", s.rejected_reachability);
  f("rejected_collision", s.rejected_collision);
  f("rejected_visibility", s.rejected_visibility);
  f("rejected_measurability", s.rejected_measurability);
  f("plans_tried", s.plans_tried);
  f("plans_succeeded", s.plans_succeeded);
  f("last_update_duration_s", s.last_update_duration_s);
  f("has_target", s.has_target);
  f("target_x", s.target_x);
  f("target_y", s.target_y);
  f("target_z", s.target_z);
}

template <class F>
void for_each_field(const ComponentTimingSample& s, F&& f) {
  f("component", s.component.view());
  f("stamp_s", s.stamp_s);
  f("steps", s.steps);
  f("mean_step_s", s.mean_step_s);
  f("p99_step_s", s.p99_step_s);
  f("max_step_s", s.max_step_s);
  f("overruns", s.overruns);
  f("ring_drops", s.ring_drops);
  f("deadline_misses", s.deadline_misses);
}

template <class F>
void for_each_field(const ObjectStatsSample& s, F&& f) {
  f("stamp_s", s.stamp_s);
  f("frames", s.frames);
  f("map_iteration", s.map_iteration);
  f("objects", s.objects);
  f("objects_complete", s.objects_complete);
  f("object_frontier_triangles", s.object_frontier_triangles);
  f("object_area_m2", s.object_area_m2);
  f("likely_changed_triangles", s.likely_changed_triangles);
  f("near_changed_frontier", s.near_changed_frontier);
  f("added_pixels", s.added_pixels);
  f("removed_pixels", s.removed_pixels);
  f("evidence_pixels", s.evidence_pixels);
  f("detect_s", s.detect_s);
  f("fuse_s", s.fuse_s);
  f("segment_s", s.segment_s);
}

// JSON text printed as it is (an object in jsonl, after '=' in text), on one line.
struct RawJson {
  std::string_view text;
};
// JSON's line breaks are whitespace between tokens (its strings hold none): dropping them keeps
// one sample per line.
void append_one_line(std::string& out, std::string_view json) {
  for (const char c : json) {
    if (c != '\n' && c != '\r') out += c;
  }
}

template <class F>
void for_each_field(const RunSummarySample& s, F&& f) {
  f("config", std::string_view(s.config));
  f("iterations", s.iterations);
  f("runtime_virtual_s", s.runtime_virtual_s);
  f("runtime_wall_s", s.runtime_wall_s);
  f("distance_traveled_m", s.distance_traveled_m);
  f("distance_traveled_me", s.distance_traveled_me);
  f("view_targets", s.view_targets);
  f("planning_success_rate", s.planning_success_rate);
  f("avg_update_time_s", s.avg_update_time_s);
  f("surface_coverage", s.surface_coverage);
  f("free_space_completeness", s.free_space_completeness);
  f("frontier_triangles_remaining", s.frontier_triangles_remaining);
  f("terminated_because", std::string_view(s.terminated_because));
  f("metrics", RawJson{s.metrics_json});
}

template <class T>
void append_number(std::string& out, T value) {
  std::array<char, 32> buf;
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  out.append(buf.data(), ec == std::errc() ? end : buf.data());
}

void append_json_string(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static constexpr char kHex[] = "0123456789abcdef";
          out += "\\u00";
          out += kHex[(c >> 4) & 0xf];
          out += kHex[c & 0xf];
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

struct JsonField {
  std::string& out;
  void key(std::string_view k) {
    out += ",\"";
    out += k;
    out += "\":";
  }
  void operator()(std::string_view k, double v) {
    key(k);
    if (std::isfinite(v)) {
      append_number(out, v);
    } else {
      out += "null";
    }
  }
  void operator()(std::string_view k, std::uint64_t v) {
    key(k);
    append_number(out, v);
  }
  void operator()(std::string_view k, std::int64_t v) {
    key(k);
    append_number(out, v);
  }
  void operator()(std::string_view k, bool v) {
    key(k);
    out += v ? "true" : "false";
  }
  void operator()(std::string_view k, RawJson v) {
    key(k);
    if (v.text.empty()) out += "null";
    append_one_line(out, v.text);
  }
  void operator()(std::string_view k, std::string_view v) {
    key(k);
    append_json_string(out, v);
  }
};

struct TextField {
  std::string& out;
  void key(std::string_view k) {
    out += ' ';
    out += k;
    out += '=';
  }
  void operator()(std::string_view k, double v) {
    key(k);
    if (std::isnan(v)) {
      out += "nan";
    } else if (std::isinf(v)) {
      out += v > 0 ? "inf" : "-inf";
    } else {
      append_number(out, v);
    }
  }
  void operator()(std::string_view k, std::uint64_t v) {
    key(k);
    append_number(out, v);
  }
  void operator()(std::string_view k, std::int64_t v) {
    key(k);
    append_number(out, v);
  }
  void operator()(std::string_view k, bool v) {
    key(k);
    out += v ? "true" : "false";
  }
  void operator()(std::string_view k, RawJson v) {
    key(k);
    append_one_line(out, v.text);
  }
  void operator()(std::string_view k, std::string_view v) {
    key(k);
    // Quote strings that would not read back as one token.
    if (v.empty() || v.find_first_of(" \t\"=") != std::string_view::npos) {
      append_json_string(out, v);
    } else {
      out += v;
    }
  }
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string format_jsonl(const AnySample& sample) {
  std::string out = "{\"topic\":";
  append_json_string(out, topic_name(topic_of(sample)));
  std::visit([&](const auto& s) { for_each_field(s, JsonField{out}); }, sample);
  out += '}';
  return out;
}

std::string format_text(const AnySample& sample) {
  std::string out = topic_name(topic_of(sample));
  std::visit([&](const auto& s) { for_each_field(s, TextField{out}); }, sample);
  return out;
}

int telemetry_command(const TelemetryCommandOptions& options, std::ostream& out,
                      std::ostream& err) {
  std::vector<Topic> topics;
  for (const std::string& name : options.topics) {
    const std::optional<Topic> t = parse_topic(name);
    if (!t) {
      err << "telemetry: unknown topic '" << name
          << "' (expected one of camera_pose, map_stats, view_selection_stats, component_timing, "
             "object_stats, run_summary, with or without the vantage/ prefix)\n";
      return kTelemetryExitUsage;
    }
    bool seen = false;
    for (Topic have : topics) seen = seen || have == *t;
    if (!seen) topics.push_back(*t);
  }
  if (topics.empty()) topics = all_topics();
  const bool jsonl = options.format == "jsonl";
  if (!jsonl && options.format != "text") {
    err << "telemetry: --format: expected text or jsonl, got '" << options.format << "'\n";
    return kTelemetryExitUsage;
  }
  if (!(options.timeout_s >= 0.0) || !std::isfinite(options.timeout_s)) {
    err << "telemetry: --timeout: expected seconds >= 0, got " << options.timeout_s << "\n";
    return kTelemetryExitUsage;
  }
  if (options.domain_id < 0 || options.domain_id > 232) {
    err << "telemetry: --domain: expected 0 .. 232, got " << options.domain_id << "\n";
    return kTelemetryExitUsage;
  }

  if (options.cpu < -1 || options.cpu >= runtime::cpu_count()) {
    err << "telemetry: --cpu: expected -1 .. " << runtime::cpu_count() - 1 << ", got "
        << options.cpu << "\n";
    return kTelemetryExitUsage;
  }

  try {
    const auto start = std::chrono::steady_clock::now();
    // This thread waits for the samples; DDS's threads, started now, inherit the CPU.
    const runtime::ScopedCpuPin pin(options.cpu, "telemetry: --cpu");
    TelemetrySubscriber subscriber(options.domain_id, topics);
    std::array<std::uint64_t, kTopicCount> got{};
    auto complete = [&] {
      if (options.count == 0) return false;
      for (Topic t : topics) {
        if (got[static_cast<std::size_t>(t)] < options.count) return false;
      }
      return true;
    };
    std::vector<AnySample> samples;
    std::string line;
    while (true) {
      double wait_s = 0.1;
      if (options.timeout_s > 0.0) {
        const double left = options.timeout_s - seconds_since(start);
        if (left <= 0.0) break;
        wait_s = std::min(wait_s, left);
      }
      samples.clear();
      subscriber.wait(samples, wait_s);
      for (const AnySample& s : samples) {
        line = jsonl ? format_jsonl(s) : format_text(s);
        line += '\n';
        out << line;
        ++got[s.index()];
      }
      if (!samples.empty()) out.flush();
      if (complete()) return kTelemetryExitOk;
    }
    if (options.count == 0) return kTelemetryExitOk;
    err << "telemetry: timed out after " << options.timeout_s << " s:";
    for (Topic t : topics) {
      err << ' ' << topic_name(t) << ' ' << got[static_cast<std::size_t>(t)] << '/'
          << options.count;
    }
    err << '\n';
    return kTelemetryExitTimeout;
  } catch (const std::exception& e) {
    err << e.what() << '\n';
    return kTelemetryExitDdsError;
  }
}

}  // namespace vantage::telemetry
