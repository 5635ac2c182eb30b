vantage_add_library(mapping
  SOURCES src/map_config.cpp src/map_snapshot.cpp src/tsdf_map.cpp src/marching_cubes_table.cpp
          src/mesh.cpp src/completeness.cpp src/mapping_component.cpp src/mapping_component.cpp
  PUBLIC_DEPS vantage::common vantage::runtime TBB::tbb vantage::runtime)
