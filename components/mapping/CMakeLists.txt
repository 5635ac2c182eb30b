# zlib (Debian zlib1g-dev): the compression and CRC-32 of map files (map_file.cpp).
find_package(ZLIB REQUIRED)
vantage_add_library(mapping
  SOURCES src/map_config.cpp src/map_snapshot.cpp src/tsdf_map.cpp src/marching_cubes_table.cpp
          src/mesh.cpp src/completeness.cpp src/mapping_component.cpp src/map_file.cpp
  PUBLIC_DEPS vantage::common vantage::runtime TBB::tbb
  PRIVATE_DEPS ZLIB::ZLIB)
