# The headers nearly every test file parses (GoogleTest, Eigen, yaml-cpp, the standard library),
# precompiled once and reused by every vantage_add_test() target: they are most of a test file's
# compile time. The carrier is an executable so that its flags are a test's (-fPIE, warnings).
add_executable(vantage_test_pch testing/pch_carrier.cpp)
target_link_libraries(vantage_test_pch PRIVATE Eigen3::Eigen yaml-cpp GTest::gtest)
target_compile_options(vantage_test_pch PRIVATE ${VANTAGE_WARNINGS})
target_precompile_headers(vantage_test_pch PRIVATE
  <gtest/gtest.h> <Eigen/Dense> <Eigen/Geometry> <yaml-cpp/yaml.h>
  <algorithm> <array> <atomic> <chrono> <cmath> <cstdint> <filesystem> <fstream> <functional>
  <iostream> <limits> <map> <memory> <mutex> <optional> <random> <set> <sstream> <string>
  <thread> <unordered_map> <variant> <vector>)

# One folder per tested library; runtime always (its concurrency tests are the TSan CI job), the
# others only when they exist and the build is not the concurrency-only one. The concurrency-only
# build also adds mapping, for the snapshot test whose reader thread runs while mapping goes on,
# and controller, for short threaded closed loops of every component.
add_subdirectory(runtime)
if(VANTAGE_CONCURRENCY_TESTS_ONLY)
  add_subdirectory(mapping)
  add_subdirectory(controller)
else()
  foreach(dir common robot mapping sim object_modeling view_selection execution controller telemetry
               robot_io integration fuzz)
    if((dir STREQUAL "telemetry" OR dir STREQUAL "robot_io") AND NOT VANTAGE_WITH_DDS)
      continue()
    endif()
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()

# Start the long end-to-end runs first (tests/test_scheduling.cmake): each directory's CTestTestfile
# includes the list after its discovered tests.
get_property(test_dirs DIRECTORY PROPERTY SUBDIRECTORIES)
foreach(dir ${test_dirs})
  set_property(DIRECTORY ${dir} APPEND PROPERTY TEST_INCLUDE_FILES
               ${CMAKE_CURRENT_SOURCE_DIR}/test_scheduling.cmake)
endforeach()
