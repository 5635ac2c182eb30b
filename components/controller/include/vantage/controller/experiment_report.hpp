// What `vantage experiment` writes next to runs/: table.md (the paper's table 1/2 columns per
// valuation, ours as mean (min–max) over the completed runs, the paper's per-run figures beside),
// runs.csv (one row per run with every figure of its metrics.json) and completeness.svg
// (free-space completeness over view-selection updates, one curve per table row: the mean over
// its completed runs, like the paper's fig. 7), coverage_distance.svg (surface coverage over
// distance traveled, the same means), and for suites with object modeling runs
// objects_frontier.svg (the paper's §7.3 score over mapping iterations, one curve per run).
// Thread safety: pure functions; write_experiment_report() writes each file atomically.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/experiment_suite.hpp"
#include "vantage/controller/results.hpp"

namespace vantage::controller {

enum class RunRecordStatus { kDone, kFailed, kInterrupted };
const char* to_string(RunRecordStatus status);

// One run of a suite that started (runs that never started have no record).
struct RunRecord {
  std::string name;   // SuiteRun::name
  std::string group;  // SuiteRun::group
  RunRecordStatus status = RunRecordStatus::kDone;
  std::string error;  // why it failed, empty otherwise
  Metrics metrics;    // partial when interrupted
  std::vector<SeriesRow> series;
};

// One run of one algorithm in the paper's tables 1 and 2, as printed there.
struct PaperRun {
  double runtime_s;
  double distance_traveled_m;
  int view_targets;
  int planning_success_pct;
  double avg_update_time_s;
};
struct PaperRow {
  std::string_view valuation;  // the registry's name, e.g. "distance-to-cam"
  std::vector<PaperRun> runs;  // table 1: runs 1, 2, 3; table 2: one run
};
// The rows of a paper table in the paper's order (empty for kNone).
std::span<const PaperRow> paper_rows(PaperTable table);

// `provenance` goes under the title: the command, the machine, the date.
std::string experiment_table_md(const Suite& suite, const std::vector<RunRecord>& records,
                                const std::string& provenance);
std::string runs_csv(const std::vector<RunRecord>& records);
// The curves of completeness.svg, one per table row with completed runs: their mean free-space
// completeness at view-selection updates 0 .. the most any of them made (at most 501 points). A
// run that has ended keeps its final value; before its first row it has its first value.
std::vector<PlotCurve> completeness_curves(const Suite& suite,
                                           const std::vector<RunRecord>& records);
std::string experiment_completeness_svg(const Suite& suite, const std::vector<RunRecord>& records);
// The curves of coverage_distance.svg: the same means of surface coverage over distance traveled
// (m), 0 .. the longest run's distance in 500 steps.
std::vector<PlotCurve> coverage_distance_curves(const Suite& suite,
                                                const std::vector<RunRecord>& records);
std::string experiment_coverage_distance_svg(const Suite& suite,
                                             const std::vector<RunRecord>& records);
// The §7.3 score (SeriesRow::near_changed_frontier) over iterations; nullopt when no run has it.
std::optional<std::string> objects_frontier_svg(const Suite& suite,
                                                const std::vector<RunRecord>& records);

// Writes table.md, runs.csv, completeness.svg, coverage_distance.svg (and objects_frontier.svg)
// into `dir`. Throws
// std::runtime_error naming the file when one cannot be written.
void write_experiment_report(const std::filesystem::path& dir, const Suite& suite,
                             const std::vector<RunRecord>& records, const std::string& provenance);

}  // namespace vantage::controller
