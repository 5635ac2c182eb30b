# One folder per tested library; runtime always (its concurrency tests are the TSan CI job), the
# others only when they exist and the build is not the concurrency-only one.
add_subdirectory(runtime)
if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY)
  foreach(dir common mapping sim view_selection execution controller telemetry integration)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()
