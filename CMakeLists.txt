cmake_minimum_required(VERSION 3.25)
project(vantage VERSION 0.1.0 LANGUAGES C CXX)

# Options: what to build. The library folders always build; tests, benchmarks and the DDS
# telemetry are switchable so an embedded controller build can leave them out.
option(VANTAGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VANTAGE_BUILD_PERF "Build the Google Benchmark binaries in perf/ (needs the peer libraries)" ON)
option(VANTAGE_WITH_DDS "Build the Cyclone DDS telemetry component" ON)
option(VANTAGE_CONCURRENCY_TESTS_ONLY
       "Build the libraries and only the tests labelled concurrency (the tsan CI job)" OFF)
option(VANTAGE_FUZZ "Also build the libFuzzer binaries of tests/fuzz (the fuzz preset: clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(VantageTargets)  # vantage_add_library(), vantage_add_test(), warning flags

# Adds a top-level folder; every folder of the layout has a CMakeLists.txt.
macro(vantage_add_folder dir)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endmacro()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

vantage_add_folder(runtime)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(Simbody 3.7 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(urdfdom REQUIRED)  # URDF arms (components/robot)
find_package(CHOLMOD REQUIRED)  # geodesic distances (components/object_modeling); cmake/FindCHOLMOD.cmake
if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY AND (VANTAGE_BUILD_TESTS OR VANTAGE_BUILD_PERF))
  find_package(orocos_kdl REQUIRED)  # the arms' kinematics reference (tests/robot, perf/)
endif()
if(VANTAGE_WITH_DDS)
  find_package(CycloneDDS 0.10 REQUIRED)
endif()
vantage_add_folder(components)
vantage_add_folder(sim)

if(VANTAGE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  vantage_add_folder(tests)
endif()

if(VANTAGE_BUILD_PERF)
  find_package(benchmark REQUIRED)
  vantage_add_folder(perf)
endif()

include(VantagePackage)  # install rules + exported CMake package (find_package(vantage))
