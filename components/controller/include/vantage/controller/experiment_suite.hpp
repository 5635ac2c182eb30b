// An experiment suite (`vantage experiment SUITE.yaml`): a list of run blocks, each the cross
// product configs × valuations × seeds with the same overrides; docs/config.md lists the keys.
//
//   name: table1                       # default: the file's stem
//   paper_table: table1                # table1 | table2 | none: the paper's figures beside ours
//   runs:
//     - configs: [../simenv1_free_flyer.yaml]   # relative to the suite file
//       valuations: [random-frontier, distance-to-cam]
//       seeds: [1, 2, 3]               # default [1]
//       set: {telemetry.enabled: false, limits: {max_virtual_time_s: 3000}}   # like --set
//       tag: short                     # optional: appended to run names and table rows
//       background_from: <run name>    # optional: object_modeling.background_map is that earlier
//                                      # run's map.vmap (it runs first; §7.3's change detection)
//
// load_suite() reads it strictly (an unknown key is a one-line error naming the file, line and
// key); validate_suite() then loads every run's config with its overrides, checks its valuation
// against the registry and its scene, map and camera, so that a typo fails before the first run.
// Thread safety: plain values.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "vantage/controller/run_config.hpp"

namespace vantage::controller {

enum class PaperTable { kNone, kTable1, kTable2, kTable3, kTable4 };

struct SuiteRun {
  std::string name;   // <config>-<valuation>-s<seed>[-<tag>]: its folder under runs/
  std::string group;  // its table row and plot curve: valuation[ · config][ · tag]
  std::filesystem::path config_file;
  std::string valuation;
  std::uint64_t seed = 1;
  std::string tag;
  std::vector<std::string> overrides;  // the block's set:, then valuation= and seed=
  // background_from: the earlier run whose map.vmap is this run's background map (empty: none).
  std::string background_from;
  // For messages: "<suite>:<line>: runs[i].configs[j]" and "...: runs[i].valuations[k]".
  std::string where, valuation_where;
};

struct Suite {
  std::filesystem::path file;
  std::string name;
  PaperTable paper_table = PaperTable::kNone;
  std::vector<SuiteRun> runs;  // block by block; within a block config, valuation, seed order
};

// Reads and expands a suite. Throws ConfigError (one line: "<file>:<line>: <key>: expected ...")
// for unknown keys, wrong types, a config file that does not exist, an empty cross product,
// valuation/seed inside set:, two runs with the same name, or a background_from that names no
// earlier run.
Suite load_suite(const std::filesystem::path& file);

// Validates every run and returns their configs, in run order. Throws ConfigError naming the
// suite's line and the run: an unregistered valuation (the registry's message), a config that
// does not load with the overrides, a scene that does not load, an invalid map or camera.
std::vector<RunConfig> validate_suite(const Suite& suite);

const char* to_string(PaperTable table);

}  // namespace vantage::controller
