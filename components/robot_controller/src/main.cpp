// vantage_controller: the embedded robot controller (docs/robot_io.md).
//   vantage_controller CONFIG.yaml [--set key=value]... [--out DIR] [--quiet]
#include <CLI/CLI.hpp>

#include <iostream>

#include "vantage/robot_controller/robot_controller.hpp"

int main(int argc, char** argv) {
  CLI::App app{"vantage_controller: drives a robot over DDS (ROS 2 topics) to complete its map"};
  vantage::robot_controller::ControllerCommandOptions options;
  std::string out_dir;
  app.add_option("config", options.config, "run configuration (YAML)")->required();
  app.add_option("--set", options.overrides, "override a config key: key=value (repeatable)");
  app.add_option("--out", out_dir,
                 "results directory (default results/<config>-controller-<time>)");
  app.add_flag("--quiet", options.quiet, "no progress line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  options.out_dir = out_dir;
  return vantage::robot_controller::controller_command(options, std::cout, std::cerr);
}
