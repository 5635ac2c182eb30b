// Tests of a run-config block's read(YamlReader&): the block `name` of a YAML text read into a
// fresh config, and the check that a bad block is one ConfigError line naming the file and key.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "vantage/common/yaml_reader.hpp"

namespace vantage::testing {

// Reads block `name` of `yaml` (file name "run.yaml") into a default Config.
template <class Config>
Config read_block(const std::string& yaml, const char* name) {
  YamlReader root = YamlReader::from_string(yaml, "run.yaml");
  YamlReader block = root.child(name);
  Config config;
  config.read(block);
  return config;
}

// Reading block `name` of `yaml` throws one line naming run.yaml and `key`.
template <class Config>
void expect_block_error(const std::string& yaml, const char* name, const std::string& key) {
  try {
    (void)read_block<Config>(yaml, name);
    ADD_FAILURE() << "no error for " << yaml;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run.yaml:"), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

}  // namespace vantage::testing
