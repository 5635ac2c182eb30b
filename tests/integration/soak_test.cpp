// Soak: reduced SIMENV1 closed loops back to back in one process, as an experiment suite runs
// them: VANTAGE_SOAK_RUNS runs (default 200) under the threaded executor, every tenth one under
// the stepped executor. After the first ten runs (TBB's and Embree's pools, allocator arenas
// warmed), resident memory may grow by at most 5 % (the lowest of the last ten runs against that
// of runs 11-20), and the open file descriptors and threads must come back to what they were; every
// stepped run must give the first one's results.
#include <malloc.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/results.hpp"
#include "vantage/controller/run_config.hpp"

namespace vantage::controller {
namespace {

const std::filesystem::path kReduced = "tests/controller/data/reduced_simenv1.yaml";

std::size_t entries_in(const char* dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

// The process's threads once those that are exiting are gone: pthread_join returns when the
// kernel clears the thread's id, a moment before its /proc/self/task entry goes. Waits up to 1 s
// for the count to come down to `at_most`; a leaked thread stays.
std::size_t settled_threads(std::size_t at_most) {
  std::size_t n = entries_in("/proc/self/task");
  for (int i = 0; i < 100 && n > at_most; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    n = std::min(n, entries_in("/proc/self/task"));
  }
  return n;
}

// Anonymous resident memory (RssAnon: heap, stacks) after giving freed heap back to the OS: what
// the process still holds, without the allocator's caching (which swings by tens of MiB between
// runs) and without file-backed pages (code, libraries), which the kernel drops and reloads as
// other processes need the memory (a total that fell from 75 to 50 MiB for one window under a
// loaded ctest).
double resident_mib() {
  ::malloc_trim(0);
  std::ifstream status("/proc/self/status");
  std::string key;
  double kib = 0.0;
  while (status >> key) {
    if (key == "RssAnon:") {
      status >> kib;
      break;
    }
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return kib / 1024.0;
}

// The results that the stepped executor makes deterministic (wall times aside).
std::string deterministic_results(RunOutcome o) {
  clear_machine_figures(o.metrics);
  for (SeriesRow& r : o.series) r.wall_time_s = 0.0;
  return metrics_json(o.metrics) + series_csv(o.series);
}

double lowest(const std::vector<double>& v, std::size_t begin, std::size_t end) {
  return *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(begin),
                           v.begin() + static_cast<std::ptrdiff_t>(end));
}

TEST(SoakTest, BackToBackClosedLoopsLeakNothing) {
  const char* env = std::getenv("VANTAGE_SOAK_RUNS");
  const int runs = env != nullptr ? std::atoi(env) : 200;
  ASSERT_GE(runs, 30) << "VANTAGE_SOAK_RUNS: 10 warm-up runs, then two windows of 10";
  // Short runs: the same code paths, many of them. Real time under the threaded executor: T_map
  // of 30 ms (about 2 s per run).
  const RunConfig threaded = load_run_config(
      kReduced, {"limits.max_iterations=60", "executor=threaded", "timing.t_map_s=0.03"});
  const RunConfig stepped = load_run_config(kReduced, {"limits.max_iterations=60"});
  std::string first_stepped;
  std::vector<double> resident;  // MiB after each run from the 11th on
  std::size_t baseline_fds = 0, baseline_threads = 0;
  for (int i = 0; i < runs; ++i) {
    const bool is_stepped = i % 10 == 0;
    const RunOutcome o = run_closed_loop(is_stepped ? stepped : threaded);
    ASSERT_TRUE(o.run.ok()) << "run " << i << ": " << o.run.error;
    // Threaded: the frames in flight when the limit is seen are still integrated (7 under ASan).
    ASSERT_GE(o.metrics.iterations, 60u) << "run " << i;
    if (is_stepped) {
      ASSERT_EQ(o.metrics.iterations, 60u) << "run " << i;
      const std::string results = deterministic_results(o);
      if (first_stepped.empty()) {
        first_stepped = results;
      } else {
        EXPECT_EQ(results, first_stepped) << "stepped run " << i << " differs from run 0";
      }
    }
    if (i < 10) continue;
    resident.push_back(resident_mib());
    if (i % 10 == 9) std::cout << "run " << i + 1 << ": resident " << resident.back() << " MiB\n";
    if (i == 10) {
      baseline_fds = entries_in("/proc/self/fd");
      baseline_threads = settled_threads(1);  // the fewest seen within 1 s
    } else {
      EXPECT_LE(entries_in("/proc/self/fd"), baseline_fds) << "file descriptors leak, run " << i;
      EXPECT_LE(settled_threads(baseline_threads), baseline_threads) << "threads leak, run " << i;
    }
  }
  // After a run the process holds one of a few sizes (90 or 120 MiB here, once 150 and once 64:
  // the allocator's thread arenas come and go with the threads). A leak lifts every size, so the
  // last ten runs' lowest must stay within 5 % of the first ten's median, which a lone low run
  // cannot pull down.
  std::vector<double> first_window(resident.begin(), resident.begin() + 10);
  std::nth_element(first_window.begin(), first_window.begin() + 5, first_window.end());
  const double first = first_window[5];
  const double last = lowest(resident, resident.size() - 10, resident.size());
  std::cout << runs << " runs: resident " << first << " MiB (median of runs 11-20), " << last
            << " MiB (lowest of the last 10), growth " << 100.0 * (last / first - 1.0) << " %; "
            << baseline_fds << " file descriptors, " << baseline_threads << " threads\n";
  EXPECT_LE(last, 1.05 * first);
}

}  // namespace
}  // namespace vantage::controller
