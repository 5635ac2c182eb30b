// Test helper for results_test: runs the reduced closed loop once, writes its results complete
// into REF_DIR, prints "ready", then writes the same results into VICTIM_DIR again and again
// until it is killed. Every file a kill leaves in VICTIM_DIR must equal REF_DIR's.
//   results_writer CONFIG REF_DIR VICTIM_DIR [key=value ...]
#include <iostream>
#include <string>
#include <vector>

#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/results.hpp"
#include "vantage/controller/run_config.hpp"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: results_writer CONFIG REF_DIR VICTIM_DIR [key=value ...]\n";
    return 2;
  }
  using namespace vantage::controller;
  const std::vector<std::string> overrides(argv + 4, argv + argc);
  const RunOutcome outcome = run_closed_loop(load_run_config(argv[1], overrides));
  write_results(argv[2], outcome);
  std::cout << "ready" << std::endl;
  for (;;) write_results(argv[3], outcome);
}
