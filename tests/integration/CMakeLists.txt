# End-to-end tests across processes: `vantage run` publishing, `vantage telemetry` subscribing.
if(VANTAGE_WITH_DDS)
  vantage_add_test(telemetry_run_test SOURCES telemetry_run_test.cpp DEPS vantage::common)
  target_compile_definitions(telemetry_run_test PRIVATE
    VANTAGE_BINARY="$<TARGET_FILE:vantage>" VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(telemetry_run_test vantage)
endif()
