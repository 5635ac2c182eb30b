# Helpers shared by every folder: one library target per folder with a vantage:: alias, the
# project's warning flags on our code only, and GoogleTest registration.

# -Wno-maybe-uninitialized: at -O3 GCC 12 reports the inline storage of Eigen vectors with a fixed
# maximum size (robot::Configuration) as maybe-uninitialized where they are copied; the copies are
# of initialized coefficients (Eigen copies only size() of them), a false positive.
set(VANTAGE_WARNINGS -Wall -Wextra -Werror -Wno-error=deprecated-declarations)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND VANTAGE_WARNINGS -Wno-maybe-uninitialized)  # clang (the fuzz preset) has no such
endif()

# Records every library target so VantagePackage.cmake can install and export them.
set_property(GLOBAL PROPERTY VANTAGE_LIBRARY_TARGETS "")

# vantage_add_library(<name> [SOURCES ...] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [HEADER_ONLY])
# Creates target vantage_<name> with alias vantage::<name>; headers under
# ${CMAKE_CURRENT_SOURCE_DIR}/include are installed.
function(vantage_add_library name)
  cmake_parse_arguments(ARG "HEADER_ONLY" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target vantage_${name})
  if(ARG_HEADER_ONLY)
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
    target_compile_features(${target} INTERFACE cxx_std_20)
  else()
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    target_compile_options(${target} PRIVATE ${VANTAGE_WARNINGS})
    target_compile_features(${target} PUBLIC cxx_std_20)
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME vantage_${name})
  add_library(vantage::${name} ALIAS ${target})
  set_property(GLOBAL APPEND PROPERTY VANTAGE_LIBRARY_TARGETS ${target})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          OPTIONAL)
endfunction()

# vantage_add_test(<name> SOURCES ... DEPS ... [LABELS ...] [PROPERTIES <name> <value> ...])
# One executable per unit test file; tests are discovered so each TEST() is a CTest test.
function(vantage_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/testing)
  target_compile_options(${name} PRIVATE ${VANTAGE_WARNINGS})
  target_precompile_headers(${name} REUSE_FROM vantage_test_pch)  # tests/CMakeLists.txt
  # An empty LABELS value would shift the name/value pairs after it.
  set(properties ${ARG_PROPERTIES})
  if(ARG_LABELS)
    list(PREPEND properties LABELS "${ARG_LABELS}")
  endif()
  if(properties)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties}
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endfunction()

# vantage_add_executable(<name> SOURCES ... DEPS ...)
function(vantage_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # The concurrency-only build (tsan CI job) builds its tests, not the tools and the CLI.
  if(VANTAGE_CONCURRENCY_TESTS_ONLY AND NOT name MATCHES "_test$")
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_compile_options(${name} PRIVATE ${VANTAGE_WARNINGS})
endfunction()
