// Fuzz target: a PLY mesh file (ASCII or binary, either byte order), as scenes load them.
#include "fuzz_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vantage::fuzz::check_mesh_loader(data, size, ".ply",
                                   [](const auto& path) { return vantage::load_ply(path); });
  return 0;
}
