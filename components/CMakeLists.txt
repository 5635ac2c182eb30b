# One folder per component, each a library (vantage::<folder>). common/ holds the geometry and
# I/O types that every component and sim/ share.
foreach(dir common robot mapping object_modeling view_selection execution telemetry robot_io
        controller robot_controller)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
