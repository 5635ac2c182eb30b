# Object modeling (paper §7.3): geodesic distances on the map's labeled mesh (heat method with
# CHOLMOD; Dijkstra over mesh edges as the reference). CHOLMOD stays private: the public header
# includes no SuiteSparse header.
vantage_add_library(object_modeling
  SOURCES src/geodesic.cpp
  PUBLIC_DEPS vantage::common vantage::mapping
  PRIVATE_DEPS SuiteSparse::cholmod TBB::tbb)
