// TelemetryHub: the telemetry component. It owns the DDS participant, one writer per topic and one
// thread; components report through Reporter handles whose report() is a single ring push.
//
//   TelemetryHub hub(config.telemetry);                  // throws if DDS cannot start
//   Reporter reporter = hub.make_reporter("mapping");    // at setup, once per reporting thread
//   ...
//   reporter.report(MapStatsSample{...});                // in step(): ring push, never blocks
//   ...
//   hub.publish_run_summary(summary);                    // at the end: reliable, waits for acks
//
// Data path: each Reporter owns one SpscRing (single producer: the reporting thread; single
// consumer: the hub thread). The hub thread drains every ring, keeps the newest sample per topic
// (per component for ComponentTiming) and writes it to DDS once the topic's period (1 / rate_hz)
// has passed since its previous write. Samples superseded before they were written are counted,
// not queued. Between drains the hub sleeps on a futex (Linux): with nothing pending, until a
// report, flush() or the destructor wakes it (no CPU while idle); the first report after the hub
// fell asleep wakes it (one FUTEX_WAKE on the reporting thread), reports while it is awake are a
// ring push plus a fence and a flag load. While a sample is held back by its rate limit the hub
// polls every drain_period_s until it is due, and reports do not wake it. With
// config.wake_on_report == false the hub always polls and report() never makes a syscall.
//
// QoS: camera_pose, map_stats, view_selection_stats, component_timing, object_stats are
// best-effort, volatile, keep-last 1; run_summary is reliable, transient-local, keep-last 1 (late
// joiners receive it).
//
// With config.enabled == false the hub makes no DDS call at all, starts no thread, and its
// reporters accept and discard every sample.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "vantage/runtime/run_result.hpp"
#include "vantage/runtime/spsc_ring.hpp"
#include "vantage/telemetry/samples.hpp"
#include "vantage/telemetry/telemetry_config.hpp"

namespace vantage::telemetry {

// What travels through a report ring (trivially copyable, so a push never allocates).
using ReportItem = std::variant<CameraPoseSample, MapStatsSample, ViewSelectionStatsSample,
                                ComponentTimingSample, ObjectStatsSample>;
inline constexpr std::size_t kRingTopicCount = std::variant_size_v<ReportItem>;

namespace detail {
// How reporters wake a sleeping hub thread. Shared (shared_ptr) by the hub and every channel, so
// a Reporter that outlives its hub rings a doorbell nobody listens to, harmlessly.
//
// Protocol (no lost wake-up): the hub reads `sequence`, sets `sleeping`, issues a seq_cst fence,
// re-checks its rings and requests, and only then futex-waits for `sequence` to change. A
// reporter pushes, issues a seq_cst fence and loads `sleeping`. By the two fences either the hub
// sees the pushed item (and does not sleep) or the reporter sees `sleeping` (and wakes it). Of
// the reporters that see it, the one that clears it (exchange) pays the single wake-up.
struct Doorbell {
  explicit Doorbell(bool wake_on_report_in) : wake_on_report(wake_on_report_in) {}

  // Producer side, after a successful push: wakes the hub only if it is asleep. No syscall,
  // lock or allocation unless the hub sleeps.
  void after_push() noexcept {
    if (!wake_on_report) return;
    std::atomic_thread_fence(std::memory_order_seq_cst);
    if (sleeping.load(std::memory_order_relaxed) &&
        sleeping.exchange(false, std::memory_order_acq_rel)) {
      ring();
    }
  }
  // Any thread: bumps `sequence` and wakes the hub if it waits on it (a FUTEX_WAKE syscall).
  void ring() noexcept;
  // Hub thread: sleeps while `sequence` == `seen`, at most timeout_s (< 0: no time limit).
  void wait(std::uint32_t seen, double timeout_s) noexcept;

  const bool wake_on_report;
  alignas(64) std::atomic<std::uint32_t> sequence{0};  // the futex word
  alignas(64) std::atomic<bool> sleeping{false};       // the hub is (about to be) asleep
};

// One report ring and its owner's name. Shared by the Reporter (producer) and the hub (consumer).
struct Channel {
  Channel(std::string name_in, std::size_t capacity, std::shared_ptr<Doorbell> doorbell_in)
      : name(std::move(name_in)),
        ring(capacity, runtime::OverflowPolicy::kReject),
        doorbell(std::move(doorbell_in)) {}
  std::string name;
  runtime::SpscRing<ReportItem> ring;
  std::shared_ptr<Doorbell> doorbell;
};
}  // namespace detail

// The handle a component reports through. Move-only: exactly one thread may report through a
// given Reporter (the ring is single-producer); give each reporting thread its own.
// Thread safety: report() from the owning thread only; dropped() from any thread.
// Lifetime: a Reporter may outlive its hub (its samples are then never written).
class Reporter {
 public:
  // A reporter connected to nothing: accepts and discards every sample.
  Reporter() = default;
  Reporter(Reporter&&) noexcept = default;
  Reporter& operator=(Reporter&&) noexcept = default;
  Reporter(const Reporter&) = delete;
  Reporter& operator=(const Reporter&) = delete;

  // Queue a sample for publishing: one ring push, no DDS call, no lock, no allocation, never
  // blocks. If the hub thread sleeps with nothing pending (wake_on_report), this also wakes it: one
  // FUTEX_WAKE syscall, paid by the first report after the hub fell asleep only.
  // Returns false when the ring was full: the sample is dropped and counted (dropped()).
  // Returns true otherwise (including for a disconnected reporter or a disabled hub).
  bool report(const CameraPoseSample& sample) noexcept { return push(sample); }
  bool report(const MapStatsSample& sample) noexcept { return push(sample); }
  bool report(const ViewSelectionStatsSample& sample) noexcept { return push(sample); }
  bool report(const ComponentTimingSample& sample) noexcept { return push(sample); }
  bool report(const ObjectStatsSample& sample) noexcept { return push(sample); }

  // Samples dropped so far because the ring was full.
  std::uint64_t dropped() const noexcept { return channel_ ? channel_->ring.dropped() : 0; }
  // Whether samples go anywhere (false for a default-constructed reporter or a disabled hub).
  bool connected() const noexcept { return channel_ != nullptr; }

 private:
  friend class TelemetryHub;
  explicit Reporter(std::shared_ptr<detail::Channel> channel) : channel_(std::move(channel)) {}
  template <class Sample>
  bool push(const Sample& sample) noexcept {
    if (channel_ == nullptr) return true;
    if (!channel_->ring.try_emplace(std::in_place_type<Sample>, sample)) return false;
    channel_->doorbell->after_push();
    return true;
  }
  std::shared_ptr<detail::Channel> channel_;
};

// Name of the hub thread (Linux: pthread_setname_np, as shown by top -H and /proc/.../comm).
inline constexpr const char* kHubThreadName = "vantage-telem";

// Counters of a hub since construction (any thread, a snapshot).
struct HubStats {
  std::uint64_t written[kRingTopicCount] = {};  // DDS writes per ring topic, like ReportItem
  std::uint64_t superseded = 0;  // samples replaced by a newer one before they were written
  std::uint64_t dropped = 0;     // samples rejected by full rings (all reporters, live ones)
  std::uint64_t write_errors = 0;
  std::uint64_t run_summaries = 0;
  // Times the hub thread woke from its sleep (a report, flush()/stop, a rate-limited sample
  // falling due, or a drain_period_s poll). Idle with wake_on_report: stays constant.
  std::uint64_t wakeups = 0;
};

class TelemetryHub {
 public:
  // Starts DDS (participant, topics, writers) on config.domain_id and the hub thread. Throws
  // std::runtime_error with one line "telemetry: cannot start DDS (domain N): <reason>" when
  // DDS cannot start (e.g. a bad CYCLONEDDS_URI profile, or no usable network interface).
  // With config.enabled == false nothing is started and nothing throws. The config is assumed
  // validated (TelemetryConfig::read); rates <= 0 throw std::invalid_argument.
  explicit TelemetryHub(const TelemetryConfig& config);
  // Writes the samples still pending (ignoring rate limits), stops the thread and deletes the
  // DDS entities. Never throws.
  ~TelemetryHub();
  TelemetryHub(const TelemetryHub&) = delete;
  TelemetryHub& operator=(const TelemetryHub&) = delete;

  // Setup time, any thread (takes a lock and allocates): a new reporter with its own ring of
  // `capacity` samples (>= 1). `name` identifies the reporter in diagnostics.
  Reporter make_reporter(std::string name, std::size_t capacity = 128);

  // Not real time. Has the hub thread drain every ring and write every pending sample now,
  // ignoring rate limits; waits at most timeout_s. Returns whether it completed in time (always
  // true for a disabled hub).
  bool flush(double timeout_s = 1.0);

  // Not real time, any thread. Flushes, writes the summary (reliable, transient-local) and waits
  // up to timeout_s for every currently matched reader to acknowledge it. Returns true when all
  // acknowledged (or none is matched), false on time-out or write error; a disabled hub returns
  // true and writes nothing. The summary stays available to late joiners until the hub is gone.
  bool publish_run_summary(const RunSummarySample& summary, double timeout_s = 2.0);

  bool enabled() const noexcept { return config_.enabled; }
  const TelemetryConfig& config() const noexcept { return config_; }
  HubStats stats() const;

  // Process-wide count of DDS participants created by hubs and subscribers (for tests that check
  // that a disabled hub touches no DDS).
  static std::uint64_t participants_created() noexcept;

 private:
  struct Dds;  // DDS entities (defined in the .cpp: no DDS header here)
  void run();
  // Drains every ring and writes what is due. Returns the earliest time a pending sample held
  // back by its rate limit becomes due (time_point::max() when none is).
  std::chrono::steady_clock::time_point drain_and_write(bool ignore_rate_limits);
  // Hub thread: whether any ring holds a sample.
  bool rings_nonempty() const;

  TelemetryConfig config_;
  std::unique_ptr<Dds> dds_;

  mutable std::mutex channels_mutex_;  // guards channels_ (make_reporter vs. the hub thread)
  std::vector<std::shared_ptr<detail::Channel>> channels_;
  std::atomic<std::uint64_t> dropped_retired_{0};  // drops of reporters already released

  std::shared_ptr<detail::Doorbell> doorbell_;  // wakes the hub thread (reporters, flush, stop)
  std::mutex wake_mutex_;                       // guards stop_, flush_requested_, flush_done_
  std::condition_variable flushed_cv_;
  bool stop_ = false;
  std::uint64_t flush_requested_ = 0;
  std::uint64_t flush_done_ = 0;

  std::atomic<std::uint64_t> written_[kRingTopicCount] = {};
  std::atomic<std::uint64_t> superseded_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<std::uint64_t> run_summaries_{0};
  std::atomic<std::uint64_t> wakeups_{0};
  std::thread thread_;
};

// Reports the executor's per-component figures (a RunResult's stats) as ComponentTiming
// samples stamped stamp_s; returns how many the reporter's ring took.
std::size_t report_component_timing(Reporter& reporter,
                                    const std::vector<runtime::ComponentStats>& stats,
                                    double stamp_s);

}  // namespace vantage::telemetry
