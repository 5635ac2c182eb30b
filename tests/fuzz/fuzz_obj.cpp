// Fuzz target: an OBJ mesh file, as scenes load them (tinyobjloader, triangulated).
#include "fuzz_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vantage::fuzz::check_mesh_loader(data, size, ".obj",
                                   [](const auto& path) { return vantage::load_obj(path); });
  return 0;
}
