// The shared check of the OBJ and PLY fuzz targets: a loaded mesh has triangles, finite
// vertices and indices in range (what load_mesh_file promises); else MeshError with one line.
#pragma once

#include "fuzz_support.hpp"
#include "vantage/common/mesh.hpp"

namespace vantage::fuzz {

template <class Load>
void check_mesh_loader(const std::uint8_t* data, std::size_t size, const char* extension,
                       Load&& load) {
  const auto path =
      scratch_file(std::string_view(reinterpret_cast<const char*>(data), size), extension);
  expect_value_or<MeshError>(
      [&] {
        const TriangleMesh mesh = load(path);
        if (mesh.triangles.empty()) violated("mesh: accepted without triangles");
        for (const Triangle& t : mesh.triangles)
          for (int k = 0; k < 3; ++k)
            if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= mesh.vertices.size())
              violated("mesh: a triangle indexes a missing vertex");
        for (const Vec3& v : mesh.vertices)
          if (!v.allFinite()) violated("mesh: a vertex is not finite");
      },
      extension);
}

}  // namespace vantage::fuzz
