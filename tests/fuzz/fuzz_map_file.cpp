// Fuzz target: a map file (map.vmap, object_modeling.background_map), as read_map_file reads it.
// Contract: a snapshot whose config validates, or MapFileError with one line.
#include "fuzz_support.hpp"
#include "vantage/mapping/map_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  const auto path =
      fuzz::scratch_file(std::string_view(reinterpret_cast<const char*>(data), size), ".vmap");
  fuzz::expect_value_or<mapping::MapFileError>(
      [&] {
        const mapping::MapSnapshot snapshot = mapping::read_map_file(path);
        mapping::MapConfig c = snapshot.config();
        c.threads = 1;
        c.validate();
      },
      "map file");
  return 0;
}
