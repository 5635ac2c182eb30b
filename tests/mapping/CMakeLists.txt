# One test executable per unit of components/mapping.
foreach(unit map_config tsdf_map map_snapshot mesh completeness mapping_component)
  vantage_add_test(${unit}_test SOURCES ${unit}_test.cpp DEPS vantage::mapping)
endforeach()
