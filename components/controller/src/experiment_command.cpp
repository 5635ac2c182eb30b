#include "vantage/controller/experiment_command.hpp"

#include <sys/utsname.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include "vantage/common/file_io.hpp"
#include "vantage/controller/experiment_report.hpp"
#include "vantage/controller/report.hpp"
#include "vantage/controller/results.hpp"
#include "vantage/runtime/stop_signal.hpp"

namespace vantage::controller {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// One run through the closed loop of `vantage run`, its results written into `dir` (partial
// ones too when it failed or was interrupted, like `vantage run`).
RunRecord run_one(const SuiteRun& run, const RunConfig& config, const std::filesystem::path& dir) {
  RunRecord record;
  record.name = run.name;
  record.group = run.group;
  try {
    const RunOutcome outcome = run_closed_loop(config);
    record.metrics = outcome.metrics;
    record.series = outcome.series;
    if (outcome.run.status == runtime::RunStatus::kFailed) {
      record.status = RunRecordStatus::kFailed;
      record.error = outcome.run.error;
    } else if (outcome.run.status == runtime::RunStatus::kInterrupted) {
      record.status = RunRecordStatus::kInterrupted;
    }
    write_results(dir, outcome);
  } catch (const std::exception& e) {
    record.status = RunRecordStatus::kFailed;
    record.error = e.what();
  }
  return record;
}

std::string progress_line(std::size_t done, std::size_t total, const RunRecord& r, double wall_s) {
  std::ostringstream os;
  const int width = static_cast<int>(std::to_string(total).size());
  os << "[" << std::setw(width) << done << "/" << total << "] " << r.name << ": "
     << to_string(r.status);
  if (r.status == RunRecordStatus::kFailed) {
    os << ": " << r.error;
  } else {
    const Metrics& m = r.metrics;
    os << " (" << (r.status == RunRecordStatus::kDone ? m.terminated_because : "partial results")
       << ")" << std::fixed << std::setprecision(1) << "  runtime " << m.runtime_virtual_s
       << " s  distance " << m.distance_traveled_m << " m  targets " << m.view_targets
       << "  planning " << std::setprecision(0) << 100.0 * m.planning_success_rate << "%  update "
       << std::setprecision(4) << m.avg_update_time_s << " s  coverage " << std::setprecision(3)
       << m.surface_coverage;
  }
  os << std::fixed << std::setprecision(1) << "  [wall " << wall_s << " s]\n";
  return os.str();
}

// The command, the machine and the date, for table.md.
std::string provenance(const ExperimentOptions& options, const std::filesystem::path& dir,
                       double wall_s) {
  std::ostringstream os;
  os << "Made by `vantage experiment " << options.suite.string() << " --out " << dir.string()
     << " --jobs " << options.jobs << "`";
  utsname host{};
  if (uname(&host) == 0) {
    os << " on " << host.sysname << " " << host.release << " " << host.machine;
    std::ifstream cpuinfo("/proc/cpuinfo");
    for (std::string line; std::getline(cpuinfo, line);) {
      if (line.starts_with("model name")) {
        os << ", " << line.substr(line.find(':') + 2);
        break;
      }
    }
    os << ", " << std::thread::hardware_concurrency() << " hardware threads";
  }
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  os << ", finished " << std::put_time(&tm, "%Y-%m-%d %H:%M UTC") << " after " << std::fixed
     << std::setprecision(0) << wall_s << " s of wall time.";
  return os.str();
}

}  // namespace

int experiment_command(const ExperimentOptions& options, std::ostream& out, std::ostream& err) {
  const auto start = Clock::now();
  if (options.jobs < 1) {
    err << "vantage experiment: --jobs: expected an integer >= 1, got " << options.jobs << "\n";
    return 2;
  }
  Suite suite;
  std::vector<RunConfig> configs;
  try {
    suite = load_suite(options.suite);
    configs = validate_suite(suite);
  } catch (const std::exception& e) {
    err << "vantage experiment: " << e.what() << "\n";
    return 2;
  }
  const std::filesystem::path dir =
      options.out_dir.empty() ? timestamped_results_dir(suite.name) : options.out_dir;
  try {
    prepare_output_dir(dir);
  } catch (const std::exception& e) {
    err << "vantage experiment: " << e.what() << "\n";
    return 2;
  }
  const std::size_t total = suite.runs.size();
  out << "suite " << suite.name << ": " << total << " runs validated, " << options.jobs
      << (options.jobs == 1 ? " at a time" : " at a time (update times compete for the cores)")
      << "; results in " << dir.string() << "\n"
      << std::flush;

  runtime::install_stop_signal_handlers();
  std::vector<std::optional<RunRecord>> slots(total);
  std::atomic<std::size_t> next{0};
  std::mutex out_mutex;
  std::size_t finished = 0;
  std::condition_variable slot_filled;
  // A run with background_from waits for that earlier run (taken earlier, by this or another
  // worker) and maps against its map.vmap; it fails without running when that run failed.
  auto background_of = [&](std::size_t i, RunConfig& config) -> std::string {
    const SuiteRun& run = suite.runs[i];
    if (run.background_from.empty()) return {};
    std::size_t src = 0;
    while (suite.runs[src].name != run.background_from) ++src;
    std::unique_lock lock(out_mutex);
    while (!slots[src] && runtime::stop_signal_received() == 0)
      slot_filled.wait_for(lock, std::chrono::milliseconds(200));
    config.object_modeling.background_map = dir / "runs" / run.background_from / "map.vmap";
    if (slots[src] && slots[src]->status == RunRecordStatus::kDone) return {};
    return "its background run " + run.background_from + " did not finish";
  };
  auto worker = [&] {
    while (runtime::stop_signal_received() == 0) {
      const std::size_t i = next.fetch_add(1);
      if (i >= total) return;
      RunConfig config = configs[i];
      const std::string blocked = background_of(i, config);
      const auto run_start = Clock::now();
      RunRecord record;
      if (blocked.empty()) {
        record = run_one(suite.runs[i], config, dir / "runs" / suite.runs[i].name);
      } else {
        record.name = suite.runs[i].name;
        record.group = suite.runs[i].group;
        record.status = RunRecordStatus::kFailed;
        record.error = blocked;
      }
      const std::lock_guard lock(out_mutex);
      ++finished;
      out << progress_line(finished, total, record, seconds_since(run_start)) << std::flush;
      slots[i] = std::move(record);
      slot_filled.notify_all();
    }
  };
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(options.jobs), total);
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::jthread> pool;
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
  }

  std::vector<RunRecord> records;
  bool failed = false, interrupted = runtime::stop_signal_received() != 0;
  for (auto& slot : slots) {
    if (!slot) continue;
    failed = failed || slot->status == RunRecordStatus::kFailed;
    interrupted = interrupted || slot->status == RunRecordStatus::kInterrupted;
    records.push_back(std::move(*slot));
  }
  try {
    write_experiment_report(dir, suite, records, provenance(options, dir, seconds_since(start)));
    write_experiment_html_report(dir);
  } catch (const std::exception& e) {
    err << "vantage experiment: cannot write the report: " << e.what() << "\n";
    return 1;
  }
  std::size_t done = 0;
  for (const RunRecord& r : records) done += r.status == RunRecordStatus::kDone ? 1 : 0;
  out << "suite " << suite.name << ": " << done << " of " << total << " runs done in " << std::fixed
      << std::setprecision(1) << seconds_since(start) << " s; " << (dir / "table.md").string()
      << ", runs.csv, completeness.svg, coverage_distance.svg\n  report: "
      << (dir / "report.html").string() << "\n";
  if (interrupted) {
    const int sig = runtime::stop_signal_received();
    return 128 + (sig != 0 ? sig : 2);
  }
  return failed ? 1 : 0;
}

}  // namespace vantage::controller
