# Object modeling (paper §7.3): change detection against a background map, its fusion in a change
# grid, object segmentation, the objects' own models, the runtime component, and geodesic
# distances on the map's labeled mesh (heat method with CHOLMOD; Dijkstra over mesh edges as the
# reference). CHOLMOD stays
# private: no public header includes a SuiteSparse header.
vantage_add_library(object_modeling
  SOURCES src/change_detection.cpp src/change_grid.cpp src/object_segmentation.cpp
          src/object_model_map.cpp src/object_modeling_component.cpp src/geodesic.cpp
  PUBLIC_DEPS vantage::common vantage::mapping vantage::runtime
  PRIVATE_DEPS SuiteSparse::cholmod TBB::tbb)
