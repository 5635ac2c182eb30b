# The tsan job's closed loop: one test of closed_loop_test, run as a concurrency test.
if(VANTAGE_CONCURRENCY_TESTS_ONLY)
  vantage_add_executable(closed_loop_test SOURCES closed_loop_test.cpp
                         DEPS vantage::controller GTest::gtest GTest::gtest_main)
  target_include_directories(closed_loop_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/testing)
  add_test(NAME ClosedLoopTest.ShortThreadedRunsOfEveryComponent
           COMMAND closed_loop_test --gtest_filter=ClosedLoopTest.ShortThreadedRunsOfEveryComponent
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(ClosedLoopTest.ShortThreadedRunsOfEveryComponent
                       PROPERTIES LABELS concurrency TIMEOUT 900)
  return()
endif()
vantage_add_test(run_config_test SOURCES run_config_test.cpp DEPS vantage::controller)
# One threaded closed loop at a time: RESOURCE_LOCK in tests/test_scheduling.cmake. A sanitized
# build runs them about 8 times slower (kSanitizerSlowdown, tests/testing/sanitizers.hpp).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=(address|thread)")
  set(closed_loop_timeout_s 7200)
else()
  set(closed_loop_timeout_s 900)
endif()
vantage_add_test(closed_loop_test SOURCES closed_loop_test.cpp DEPS vantage::controller
                 PROPERTIES TIMEOUT ${closed_loop_timeout_s})
vantage_add_test(experiment_suite_test SOURCES experiment_suite_test.cpp DEPS vantage::controller)
vantage_add_test(experiment_report_test SOURCES experiment_report_test.cpp
                 DEPS vantage::controller)
vantage_add_test(experiment_command_test SOURCES experiment_command_test.cpp
                 DEPS vantage::controller)
# CI runs the smoke suite through the real binary, as a user would.
add_test(NAME experiment_smoke_suite
         COMMAND ${CMAKE_COMMAND} -DVANTAGE=$<TARGET_FILE:vantage>
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/experiment_smoke
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/experiment_smoke.cmake
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(experiment_smoke_suite PROPERTIES COST 93)  # tests/test_scheduling.cmake
vantage_add_executable(results_writer SOURCES results_writer.cpp DEPS vantage::controller)
vantage_add_test(results_test SOURCES results_test.cpp DEPS vantage::controller)
target_compile_definitions(results_test PRIVATE
                           VANTAGE_RESULTS_WRITER="$<TARGET_FILE:results_writer>")
add_dependencies(results_test results_writer)
vantage_add_test(report_test SOURCES report_test.cpp DEPS vantage::controller)
# report.html in headless Chromium (make test installs chromium and chromium-driver).
vantage_add_test(report_browser_test SOURCES report_browser_test.cpp DEPS vantage::controller
                 LABELS browser)
target_compile_definitions(report_browser_test PRIVATE
                           VANTAGE_BROWSER_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/browser")
vantage_add_test(coverage_tracker_test SOURCES coverage_tracker_test.cpp DEPS vantage::controller)
target_compile_definitions(coverage_tracker_test PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vantage_add_test(oracle_test SOURCES oracle_test.cpp DEPS vantage::controller)
target_compile_definitions(oracle_test PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
