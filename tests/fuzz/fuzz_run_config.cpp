// Fuzz target: a run config (YAML) and --set overrides, as `vantage run` and vantage_controller
// load them. Input: the config's text; each line "#set key=value" (a YAML comment) is also
// applied as --set key=value. Contract: a RunConfig, or ConfigError with one line.
#include <sstream>

#include "fuzz_support.hpp"
#include "vantage/common/yaml_reader.hpp"
#include "vantage/controller/run_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.starts_with("#set ")) overrides.push_back(line.substr(5));
  const auto path = fuzz::scratch_file(text, ".yaml");
  fuzz::expect_value_or<ConfigError>([&] { (void)controller::load_run_config(path, overrides); },
                                     "run config");
  return 0;
}
