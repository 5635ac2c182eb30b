# One test executable per unit of components/mapping. map_snapshot_test has a reader thread that
# holds snapshots while mapping integrates: it is a concurrency test (run under TSan in CI).
vantage_add_test(map_snapshot_test SOURCES map_snapshot_test.cpp DEPS vantage::mapping
                 LABELS concurrency)
if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY)
  foreach(unit map_config tsdf_map mesh completeness mapping_component map_file)
    vantage_add_test(${unit}_test SOURCES ${unit}_test.cpp DEPS vantage::mapping)
  endforeach()
endif()
