// `vantage experiment SUITE.yaml [--out DIR] [--jobs N]`: validates every run of the suite, then
// runs them (one at a time by default, so that measured update times are not skewed; N at a time
// with jobs = N), each through the closed loop of `vantage run` into DIR/runs/<run name>/, with
// one progress line per finished run on `out`; finally writes DIR/table.md, DIR/runs.csv and
// DIR/completeness.svg (experiment_report.hpp).
//
// SIGINT/SIGTERM stop the running runs (their partial results are written), start no new one,
// and the report is still written for the runs that started.
// Exit codes: 0 every run done, 1 a run failed or a result could not be written, 2 bad input
// (one line on `err`, before anything ran), 128 + signal when interrupted.
#pragma once

#include <filesystem>
#include <iosfwd>

namespace vantage::controller {

struct ExperimentOptions {
  std::filesystem::path suite;
  std::filesystem::path out_dir;  // empty: results/<suite name>-<time>/
  int jobs = 1;                   // runs at the same time, >= 1
};

int experiment_command(const ExperimentOptions& options, std::ostream& out, std::ostream& err);

}  // namespace vantage::controller
