// The ordinary test suite's side of a fuzz target: feeds every file under the given folders (the
// committed seed corpus and the regression inputs of crashes found) to LLVMFuzzerTestOneInput
// once. A contract violation aborts, which fails the CTest test.
//   fuzz_<name>_replay DIR...
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <vector>

#include "fuzz_support.hpp"
#include "vantage/common/file_io.hpp"

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    if (!std::filesystem::is_directory(argv[i])) continue;  // git keeps no empty folder
    for (const auto& e : std::filesystem::recursive_directory_iterator(argv[i]))
      if (e.is_regular_file()) inputs.push_back(e.path());
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::cerr << "no inputs under the given folders\n";
    return 1;
  }
  for (const auto& path : inputs) {
    const std::string bytes = vantage::read_file(path);
    vantage::fuzz::last_verdict.clear();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const std::string& verdict = vantage::fuzz::last_verdict;
    std::cout << path.string() << " (" << bytes.size()
              << " bytes): " << (verdict.empty() ? "dropped by Cyclone's normalizer" : verdict)
              << std::endl;
  }
  std::cout << inputs.size() << " inputs replayed\n";
  return 0;
}
