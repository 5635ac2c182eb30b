// vantage_pipeline_demo: a real producer → worker → consumer graph on the ThreadedExecutor.
// The producer emits a timestamped sample every 1 ms (periodic); the worker (data-driven)
// filters each sample through a moving average; the consumer (data-driven) measures the
// producer-to-consumer latency. A monitor reads the latest filtered value through a latest-value
// port. Runs for the given seconds (default 2), then prints the executor's statistics.
// Ctrl-C stops it cleanly.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "vantage/runtime/runtime.hpp"

namespace rt = vantage::runtime;

namespace {

struct Sample {
  std::uint64_t sequence = 0;
  std::int64_t stamp_ns = 0;  // steady clock at production
  double value = 0.0;
};

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct ProducerConfig {
  double signal_frequency_hz = 5.0;
};

class Producer final : public rt::Component {
 public:
  explicit Producer(const ProducerConfig& config) : config_(config) {}
  bool step(rt::Context& ctx) override {
    Sample s{next_++, steady_ns(),
             std::sin(2.0 * M_PI * config_.signal_frequency_hz * ctx.now_s())};
    (void)out.try_push(s);
    return true;
  }
  rt::OutputPort<Sample>& out = add_output<Sample>("samples");

 private:
  ProducerConfig config_;
  std::uint64_t next_ = 0;
};

struct WorkerConfig {
  std::size_t window = 16;  // samples in the moving average
};

class Worker final : public rt::Component {
 public:
  explicit Worker(const WorkerConfig& config) : config_(config), history_(config.window, 0.0) {}
  bool step(rt::Context&) override {
    Sample s;
    if (!in.try_pop(s)) return false;
    sum_ += s.value - history_[index_];
    history_[index_] = s.value;
    index_ = (index_ + 1) % history_.size();
    s.value = sum_ / static_cast<double>(history_.size());
    (void)out.try_push(s);
    latest.try_push(s);
    return true;
  }
  rt::InputPort<Sample>& in = add_input<Sample>("samples", rt::kRequired);
  rt::OutputPort<Sample>& out = add_output<Sample>("filtered");
  rt::OutputPort<Sample>& latest = add_output<Sample>("latest");

 private:
  WorkerConfig config_;
  std::vector<double> history_;
  std::size_t index_ = 0;
  double sum_ = 0.0;
};

class Consumer final : public rt::Component {
 public:
  bool step(rt::Context&) override {
    Sample s;
    if (!in.try_pop(s)) return false;
    const double latency_s = static_cast<double>(steady_ns() - s.stamp_ns) * 1e-9;
    latency.add(latency_s);
    if (received > 0 && s.sequence != last_sequence + 1) gaps += s.sequence - last_sequence - 1;
    last_sequence = s.sequence;
    ++received;
    return true;
  }
  rt::InputPort<Sample>& in = add_input<Sample>("filtered", rt::kRequired);
  rt::DurationStats latency{1 << 16};
  std::uint64_t received = 0;
  std::uint64_t last_sequence = 0;
  std::uint64_t gaps = 0;
};

class Monitor final : public rt::Component {
 public:
  bool step(rt::Context&) override {
    const rt::LatestView<Sample> view = in.read();
    if (!view.is_new) return false;
    ++updates;
    last_value = view.value->value;
    return true;
  }
  rt::InputPort<Sample>& in = add_latest_input<Sample>("latest", rt::kRequired);
  std::uint64_t updates = 0;
  double last_value = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  const double duration_s = argc > 1 ? std::atof(argv[1]) : 2.0;
  if (!(duration_s > 0.0)) {
    std::fprintf(stderr, "usage: vantage_pipeline_demo [seconds > 0]\n");
    return 2;
  }
  rt::install_stop_signal_handlers();

  rt::GraphBuilder builder;
  builder.add<Producer>("producer", rt::ScheduleConfig{.period_s = 0.001}, ProducerConfig{});
  builder.add<Worker>("worker", rt::ScheduleConfig{}, WorkerConfig{});
  builder.add<Consumer>("consumer", rt::ScheduleConfig{});
  builder.add<Monitor>("monitor", rt::ScheduleConfig{.period_s = 0.1});
  builder.connect("producer.samples", "worker.samples", {.capacity = 64});
  builder.connect("worker.filtered", "consumer.filtered",
                  {.capacity = 64, .policy = rt::OverflowPolicy::kDropOldest});
  builder.connect("worker.latest", "monitor.latest");

  rt::ThreadedExecutor executor(builder.build(), {.max_duration_s = duration_s});
  std::printf(
      "vantage_pipeline_demo: producer (1 kHz) -> worker -> consumer, monitor at 10 Hz, "
      "%.1f s\n",
      duration_s);
  const rt::RunResult result = executor.run();

  const auto& consumer = executor.graph().get<Consumer>("consumer");
  const auto& monitor = executor.graph().get<Monitor>("monitor");
  std::printf("status: %s after %.3f s\n", rt::to_string(result.status), result.elapsed_s);
  if (!result.error.empty()) std::printf("error: %s\n", result.error.c_str());
  std::printf("%s", rt::format_stats(result).c_str());
  std::printf(
      "consumer: %llu samples, %llu missing, latency mean %.1f us p99 %.1f us max %.1f us\n",
      static_cast<unsigned long long>(consumer.received),
      static_cast<unsigned long long>(consumer.gaps), consumer.latency.mean_s() * 1e6,
      consumer.latency.percentile_s(0.99) * 1e6, consumer.latency.max_s() * 1e6);
  std::printf("monitor: %llu updates, last filtered value %.4f\n",
              static_cast<unsigned long long>(monitor.updates), monitor.last_value);
  return rt::exit_code(result);
}
