// `vantage run`: loads the config, runs the closed loop with progress on the terminal, writes the
// results. Exit codes: 0 done, 1 the run failed, 2 bad input (one line on `err`), 130/143
// interrupted by SIGINT/SIGTERM (partial results are written).
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace vantage::controller {

enum class ProgressStyle { kStatusLine, kJsonl, kQuiet };

struct RunCommandOptions {
  std::filesystem::path config;
  std::vector<std::string> overrides;  // --set key=value
  std::filesystem::path out_dir;       // empty: results/<config name>-<timestamp>/
  ProgressStyle progress = ProgressStyle::kStatusLine;
};

int run_command(const RunCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace vantage::controller
