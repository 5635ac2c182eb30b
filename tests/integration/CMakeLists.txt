# End-to-end tests across processes: `vantage run` publishing, `vantage telemetry` subscribing.
if(VANTAGE_WITH_DDS)
  vantage_add_test(telemetry_run_test SOURCES telemetry_run_test.cpp DEPS vantage::common)
  target_compile_definitions(telemetry_run_test PRIVATE
    VANTAGE_BINARY="$<TARGET_FILE:vantage>" VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(telemetry_run_test vantage)
endif()
if(VANTAGE_WITH_DDS)
  vantage_add_test(sim_robot_test SOURCES sim_robot_test.cpp
                   DEPS vantage::common vantage::controller vantage::robot_io)
  target_compile_definitions(sim_robot_test PRIVATE
    VANTAGE_BINARY="$<TARGET_FILE:vantage>" VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(sim_robot_test vantage)
endif()
if(VANTAGE_WITH_DDS)
  vantage_add_test(controller_test SOURCES controller_test.cpp
                   DEPS vantage::common vantage::controller vantage::robot_io)
  target_compile_definitions(controller_test PRIVATE
    VANTAGE_BINARY="$<TARGET_FILE:vantage>"
    VANTAGE_CONTROLLER_BINARY="$<TARGET_FILE:vantage_controller_bin>"
    VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(controller_test vantage vantage_controller_bin)
endif()
