foreach(unit view_target planner view_selector path_planner snapshot_queries free_space_grid)
  vantage_add_test(${unit}_test SOURCES ${unit}_test.cpp DEPS vantage::view_selection)
endforeach()
