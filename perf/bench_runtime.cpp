// bench_runtime: vantage::runtime against its peer, in one process.
//  - SpscRing vs boost::lockfree::spsc_queue, same capacity, payloads int and a 64-byte struct:
//    throughput (items/s, producer and consumer pinned to different CPUs) and round-trip latency
//    (ping-pong through two rings).
//  - LatestSlot write + read cost (one thread).
//  - ThreadedExecutor wake-up latency: a periodic producer stamps the steady clock just before
//    its push (which notifies), a data-driven consumer reads the clock at the start of its step.
// Runs are interleaved (ours, Boost, ours, Boost, ...) and summarized by medians, since these
// shared machines are noisy. Ends with `summary: <key> = <value>` lines.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <boost/lockfree/spsc_queue.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.hpp"
#include "vantage/runtime/runtime.hpp"

namespace rt = vantage::runtime;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kCapacity = 4096;
constexpr std::uint64_t kThroughputItems = 5'000'000;
constexpr std::uint64_t kRoundTrips = 200'000;
constexpr int kRepetitions = 7;
constexpr int kProducerCpu = 0;
constexpr int kConsumerCpu = 1;

struct Payload64 {
  std::uint64_t sequence = 0;
  std::uint64_t data[7] = {};
};
static_assert(sizeof(Payload64) == 64);

std::uint64_t sequence_of(int v) {
  return static_cast<std::uint64_t>(v);
}
std::uint64_t sequence_of(const Payload64& p) {
  return p.sequence;
}
template <class T>
T make(std::uint64_t i);
template <>
int make<int>(std::uint64_t i) {
  return static_cast<int>(i);
}
template <>
Payload64 make<Payload64>(std::uint64_t i) {
  Payload64 p;
  p.sequence = i;
  p.data[0] = i;
  return p;
}

bool pin_current_thread(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

template <class T>
struct OurQueue {
  static constexpr const char* kName = "spsc_ring";
  rt::SpscRing<T> q{kCapacity};
  bool push(const T& v) { return q.try_push(v); }
  bool pop(T& v) { return q.try_pop(v); }
};

template <class T>
struct BoostQueue {
  static constexpr const char* kName = "boost_spsc";
  boost::lockfree::spsc_queue<T> q{kCapacity};
  bool push(const T& v) { return q.push(v); }
  bool pop(T& v) { return q.pop(v); }
};

std::map<std::string, std::vector<double>> g_results;

using vantage::perf::median;

template <class Queue, class T>
void BM_Throughput(benchmark::State& state, std::string key) {
  pin_current_thread(kProducerCpu);
  for (auto _ : state) {
    auto queue = std::make_unique<Queue>();
    std::atomic<bool> ready{false};
    std::uint64_t checksum = 0;
    std::thread consumer([&] {
      pin_current_thread(kConsumerCpu);
      ready.store(true, std::memory_order_release);
      T v{};
      for (std::uint64_t i = 0; i < kThroughputItems; ++i) {
        while (!queue->pop(v)) {
        }
        checksum += sequence_of(v);
      }
    });
    while (!ready.load(std::memory_order_acquire)) {
    }
    const auto start = Clock::now();
    for (std::uint64_t i = 0; i < kThroughputItems; ++i) {
      const T v = make<T>(i);
      while (!queue->push(v)) {
      }
    }
    consumer.join();
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (checksum != kThroughputItems * (kThroughputItems - 1) / 2)
      state.SkipWithError("lost items");
    state.SetIterationTime(seconds);
    g_results[key].push_back(static_cast<double>(kThroughputItems) / seconds);
    state.counters["items_per_s"] = static_cast<double>(kThroughputItems) / seconds;
  }
}

template <class Queue, class T>
void BM_RoundTrip(benchmark::State& state, std::string key) {
  pin_current_thread(kProducerCpu);
  for (auto _ : state) {
    auto ping = std::make_unique<Queue>();
    auto pong = std::make_unique<Queue>();
    std::atomic<bool> ready{false};
    std::thread echo([&] {
      pin_current_thread(kConsumerCpu);
      ready.store(true, std::memory_order_release);
      T v{};
      for (std::uint64_t i = 0; i < kRoundTrips; ++i) {
        while (!ping->pop(v)) {
        }
        while (!pong->push(v)) {
        }
      }
    });
    while (!ready.load(std::memory_order_acquire)) {
    }
    const auto start = Clock::now();
    T v{};
    for (std::uint64_t i = 0; i < kRoundTrips; ++i) {
      while (!ping->push(make<T>(i))) {
      }
      while (!pong->pop(v)) {
      }
    }
    echo.join();
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(seconds);
    const double ns = seconds * 1e9 / static_cast<double>(kRoundTrips);
    g_results[key].push_back(ns);
    state.counters["round_trip_ns"] = ns;
  }
}

void BM_LatestSlotWriteRead(benchmark::State& state) {
  rt::LatestSlot<Payload64> slot;
  Payload64 p;
  std::uint64_t sum = 0;
  for (auto _ : state) {
    ++p.sequence;
    slot.write(p);
    sum += slot.read().value->sequence;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}

// --- Executor wake-up latency ---------------------------------------------------------------
constexpr std::size_t kWakeSamples = 1000;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct Pinger final : rt::Component {
  bool step(rt::Context&) override {
    (void)out.try_push(steady_ns());  // stamp, then push (which notifies the consumer)
    return true;
  }
  rt::OutputPort<std::int64_t>& out = add_output<std::int64_t>("out");
};

struct Ponger final : rt::Component {
  Ponger() { latencies_ns.reserve(kWakeSamples * 2); }
  bool step(rt::Context&) override {
    const std::int64_t now = steady_ns();  // step start
    std::int64_t stamp = 0;
    if (!in.try_pop(stamp)) return false;
    latencies_ns.push_back(static_cast<double>(now - stamp));
    count.store(latencies_ns.size(), std::memory_order_release);
    return true;
  }
  std::vector<double> latencies_ns;
  std::atomic<std::size_t> count{0};
  rt::InputPort<std::int64_t>& in = add_input<std::int64_t>("in");
};

void BM_ExecutorWakeup(benchmark::State& state) {
  for (auto _ : state) {
    rt::GraphBuilder b;
    b.add<Pinger>("pinger", rt::ScheduleConfig{.period_s = 0.0005, .cpu = kProducerCpu});
    Ponger& ponger = b.add<Ponger>("ponger", rt::ScheduleConfig{.cpu = kConsumerCpu});
    b.connect("pinger.out", "ponger.in", {.capacity = 64});
    rt::ThreadedExecutor ex(b.build(), {.max_duration_s = 30.0});
    const rt::RunResult r = ex.run(
        [&](double) { return ponger.count.load(std::memory_order_acquire) >= kWakeSamples; });
    if (!r.ok()) state.SkipWithError(r.error.c_str());
    std::vector<double> lat = ponger.latencies_ns;
    std::sort(lat.begin(), lat.end());
    const double p50 = lat[lat.size() / 2] * 1e-3;
    const double p99 = lat[static_cast<std::size_t>(0.99 * static_cast<double>(lat.size()))] * 1e-3;
    g_results["wakeup_p50_us"].push_back(p50);
    g_results["wakeup_p99_us"].push_back(p99);
    state.SetIterationTime(r.elapsed_s);
    state.counters["p50_us"] = p50;
    state.counters["p99_us"] = p99;
  }
}

template <class T>
void register_pair(const std::string& payload, int rep) {
  const std::string tag = payload + "/rep" + std::to_string(rep);
  benchmark::RegisterBenchmark(("throughput/spsc_ring/" + tag).c_str(),
                               BM_Throughput<OurQueue<T>, T>, "tp_ours_" + payload)
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("throughput/boost_spsc/" + tag).c_str(),
                               BM_Throughput<BoostQueue<T>, T>, "tp_boost_" + payload)
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("roundtrip/spsc_ring/" + tag).c_str(), BM_RoundTrip<OurQueue<T>, T>,
                               "rt_ours_" + payload)
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("roundtrip/boost_spsc/" + tag).c_str(),
                               BM_RoundTrip<BoostQueue<T>, T>, "rt_boost_" + payload)
      ->Iterations(1)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  for (int rep = 0; rep < kRepetitions; ++rep) {
    register_pair<int>("int", rep);
    register_pair<Payload64>("64B", rep);
  }
  benchmark::RegisterBenchmark("latest_slot/write_read/64B", BM_LatestSlotWriteRead);
  benchmark::RegisterBenchmark("executor/wakeup", BM_ExecutorWakeup)
      ->Iterations(1)
      ->Repetitions(3)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  auto ratio = [](const std::string& ours, const std::string& theirs) {
    const double b = median(g_results[theirs]);
    return b > 0.0 ? median(g_results[ours]) / b : 0.0;
  };
  const double tp_int = ratio("tp_ours_int", "tp_boost_int");
  const double tp_64 = ratio("tp_ours_64B", "tp_boost_64B");
  const double rt_int = ratio("rt_ours_int", "rt_boost_int");
  const double rt_64 = ratio("rt_ours_64B", "rt_boost_64B");
  std::printf(
      "info: median throughput (M items/s): int ours %.1f boost %.1f; 64B ours %.1f "
      "boost %.1f\n",
      median(g_results["tp_ours_int"]) * 1e-6, median(g_results["tp_boost_int"]) * 1e-6,
      median(g_results["tp_ours_64B"]) * 1e-6, median(g_results["tp_boost_64B"]) * 1e-6);
  std::printf("info: median round trip (ns): int ours %.0f boost %.0f; 64B ours %.0f boost %.0f\n",
              median(g_results["rt_ours_int"]), median(g_results["rt_boost_int"]),
              median(g_results["rt_ours_64B"]), median(g_results["rt_boost_64B"]));
  std::printf(
      "info: throughput ratio int %.3f 64B %.3f; round-trip ratio int %.3f 64B %.3f "
      "(summaries are geometric means of the two payloads)\n",
      tp_int, tp_64, rt_int, rt_64);
  std::printf("info: executor wake-up p50 %.1f us (median over runs)\n",
              median(g_results["wakeup_p50_us"]));
  std::printf("summary: spsc_over_boost_throughput_ratio = %.3f\n", std::sqrt(tp_int * tp_64));
  std::printf("summary: spsc_over_boost_roundtrip_ratio = %.3f\n", std::sqrt(rt_int * rt_64));
  std::printf("summary: executor_wakeup_p99_us = %.1f\n", median(g_results["wakeup_p99_us"]));
  return 0;
}
