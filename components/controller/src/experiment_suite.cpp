#include "vantage/controller/experiment_suite.hpp"

#include <map>
#include <set>

#include "vantage/common/yaml_reader.hpp"
#include "vantage/controller/closed_loop.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/view_selection/valuation.hpp"

namespace vantage::controller {

namespace {

// set: {a: {b: 1}, c.d: [1, 2]} -> "a.b=1", "c.d=[1, 2]": the same words as --set.
void flatten_overrides(const YamlReader& set, const YAML::Node& node, const std::string& prefix,
                       std::vector<std::string>& out) {
  for (const auto& kv : node) {
    const std::string key = prefix + kv.first.as<std::string>();
    if (key == "valuation" || key == "seed") {
      set.fail(key,
               "a key other than valuation and seed (the block's valuations: and seeds: "
               "set those)");
    }
    if (kv.second.IsMap()) {
      flatten_overrides(set, kv.second, key + ".", out);
      continue;
    }
    if (!kv.second.IsScalar() && !kv.second.IsSequence()) set.fail(key, "a value");
    YAML::Emitter emitter;
    emitter << YAML::Flow << kv.second;
    out.push_back(key + "=" + emitter.c_str());
  }
}

bool is_tag(const std::string& s) {
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (!ok) return false;
  }
  return !s.empty();
}

}  // namespace

const char* to_string(PaperTable table) {
  switch (table) {
    case PaperTable::kTable1:
      return "table1";
    case PaperTable::kTable2:
      return "table2";
    case PaperTable::kTable3:
      return "table3";
    case PaperTable::kTable4:
      return "table4";
    case PaperTable::kNone:
      break;
  }
  return "none";
}

Suite load_suite(const std::filesystem::path& file) {
  YamlReader r = YamlReader::from_file(file);
  Suite suite;
  suite.file = file;
  suite.name = file.stem().string();
  r.read("name", suite.name);
  std::string paper = "none";
  r.read_choice("paper_table", paper, {"table1", "table2", "table3", "table4", "none"});
  suite.paper_table = paper == "table1"   ? PaperTable::kTable1
                      : paper == "table2" ? PaperTable::kTable2
                      : paper == "table3" ? PaperTable::kTable3
                      : paper == "table4" ? PaperTable::kTable4
                                          : PaperTable::kNone;
  if (!r.has("runs")) r.fail("runs", "a list of run blocks (this key is required)");
  std::vector<YamlReader> blocks = r.sequence("runs");
  if (blocks.empty()) r.fail("runs", "at least one run block");
  r.finish();

  std::set<std::string> names;
  for (YamlReader& b : blocks) {
    std::vector<std::string> configs, valuations;
    std::vector<std::uint64_t> seeds{1};
    std::string tag;
    b.require("configs", configs);
    b.require("valuations", valuations);
    b.read("seeds", seeds);
    if (b.read("tag", tag) && !is_tag(tag)) {
      b.fail("tag", "letters, digits, '-', '_' or '.' (it becomes part of folder names)");
    }
    std::vector<std::string> overrides;
    if (auto set = b.optional_child("set")) flatten_overrides(*set, set->node(), "", overrides);
    std::string background_from;
    b.read("background_from", background_from);
    if (!background_from.empty() && !names.count(background_from)) {
      b.fail("background_from", "the name of a run of an earlier block (e.g. " +
                                    (suite.runs.empty() ? std::string("<config>-<valuation>-s1")
                                                        : suite.runs.front().name) +
                                    "), got '" + background_from + "'");
    }
    b.finish();
    if (configs.empty()) b.fail("configs", "at least one config");
    if (valuations.empty()) b.fail("valuations", "at least one valuation");
    if (seeds.empty()) b.fail("seeds", "at least one seed");
    for (std::size_t c = 0; c < configs.size(); ++c) {
      const std::filesystem::path config = b.resolve_path(configs[c]);
      if (!std::filesystem::is_regular_file(config)) {
        throw ConfigError(b.where("configs", c) + ": expected an existing run config, got '" +
                          config.string() + "'");
      }
      for (std::size_t v = 0; v < valuations.size(); ++v) {
        for (std::uint64_t seed : seeds) {
          SuiteRun run;
          run.config_file = config;
          run.valuation = valuations[v];
          run.seed = seed;
          run.tag = tag;
          run.name = config.stem().string() + "-" + run.valuation + "-s" + std::to_string(seed) +
                     (tag.empty() ? "" : "-" + tag);
          run.overrides = overrides;
          run.background_from = background_from;
          run.overrides.push_back("valuation=" + run.valuation);
          run.overrides.push_back("seed=" + std::to_string(seed));
          run.where = b.where("configs", c);
          run.valuation_where = b.where("valuations", v);
          if (!names.insert(run.name).second) {
            throw ConfigError(b.where("valuations", v) + ": expected each run once, got run '" +
                              run.name + "' twice (a tag: tells blocks apart)");
          }
          suite.runs.push_back(std::move(run));
        }
      }
    }
  }
  std::set<std::string> config_names;
  for (const SuiteRun& run : suite.runs) config_names.insert(run.config_file.stem().string());
  for (SuiteRun& run : suite.runs) {
    run.group = run.valuation;
    if (config_names.size() > 1) run.group += " · " + run.config_file.stem().string();
    if (!run.tag.empty()) run.group += " · " + run.tag;
  }
  return suite;
}

std::vector<RunConfig> validate_suite(const Suite& suite) {
  std::map<std::filesystem::path, sim::Scene> scenes;
  std::vector<RunConfig> configs;
  configs.reserve(suite.runs.size());
  for (const SuiteRun& run : suite.runs) {
    try {
      view_selection::ValuationRegistry::instance().check_name(run.valuation);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(run.valuation_where + ": " + e.what());
    }
    try {
      RunConfig config = load_run_config(run.config_file, run.overrides);
      auto scene = scenes.find(config.require_scene());
      if (scene == scenes.end()) {
        scene = scenes.emplace(config.scene, sim::load_scene(config.scene)).first;
      }
      check_run_config(config, scene->second);
      configs.push_back(std::move(config));
    } catch (const std::exception& e) {
      throw ConfigError(run.where + ": run " + run.name + ": " + e.what());
    }
  }
  return configs;
}

}  // namespace vantage::controller
