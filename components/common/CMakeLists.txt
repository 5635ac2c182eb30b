# common/: geometry, the camera model, YAML and file I/O, triangle meshes and their files, and the
# Embree mesh ray caster that sim/ and view selection both use.
vantage_add_library(common
  SOURCES src/geometry.cpp src/camera.cpp src/yaml_reader.cpp src/file_io.cpp src/mesh.cpp
          src/input_error.cpp
          src/ray_caster.cpp
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp embree TBB::tbb
  PRIVATE_DEPS PNG::PNG tinyobjloader::tinyobjloader)
