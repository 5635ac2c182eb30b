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
