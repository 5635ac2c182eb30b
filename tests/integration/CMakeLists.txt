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
# The soak: `soak_short` (30 runs) in every suite, `soak` (200 runs, label soak) with
# `ctest --preset soak` / `make soak`.
add_executable(soak_test soak_test.cpp)
target_link_libraries(soak_test PRIVATE vantage::controller GTest::gtest GTest::gtest_main)
target_compile_options(soak_test PRIVATE ${VANTAGE_WARNINGS})
add_test(NAME soak_short COMMAND soak_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(soak_short PROPERTIES ENVIRONMENT VANTAGE_SOAK_RUNS=30 COST 60)  # test_scheduling.cmake
add_test(NAME soak COMMAND soak_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(soak PROPERTIES ENVIRONMENT VANTAGE_SOAK_RUNS=200 LABELS soak TIMEOUT 3600)
if(VANTAGE_WITH_DDS)
  vantage_add_test(dds_security_test SOURCES dds_security_test.cpp
                   DEPS vantage::common vantage::robot_io yaml-cpp)
  target_compile_definitions(dds_security_test PRIVATE
    VANTAGE_BINARY="$<TARGET_FILE:vantage>"
    VANTAGE_CONTROLLER_BINARY="$<TARGET_FILE:vantage_controller_bin>"
    VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(dds_security_test vantage vantage_controller_bin)
endif()
