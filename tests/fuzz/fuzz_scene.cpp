// Fuzz target: a scene file (YAML: solids, meshes, ground truth), as load_scene reads it.
// Mesh paths resolve against config/scenes/ (the fuzzer runs in the source tree). Contract: a
// Scene whose world mesh indexes its own vertices, or ConfigError with one line.
#include "fuzz_support.hpp"
#include "vantage/common/yaml_reader.hpp"
#include "vantage/sim/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_value_or<ConfigError>(
      [&] {
        const sim::Scene scene = sim::load_scene_from_string(text, "config/scenes/fuzz_scene.yaml");
        const TriangleMesh& mesh = scene.triangles();
        for (const Triangle& t : mesh.triangles)
          for (int k = 0; k < 3; ++k)
            if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= mesh.vertices.size())
              fuzz::violated("scene: a triangle indexes a missing vertex");
        for (const Vec3& v : mesh.vertices)
          if (!v.allFinite()) fuzz::violated("scene: a vertex is not finite");
      },
      "scene");
  return 0;
}
