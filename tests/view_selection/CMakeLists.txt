foreach(unit view_target planner view_selector path_planner snapshot_queries free_space_grid
        info_gain_valuation traversal_cost_valuation info_traversal_valuation
        valuation_conformance joint_space_path_planner changed_distance
        valuation frontier_clusters tour global_tour_valuation)
  vantage_add_test(${unit}_test SOURCES ${unit}_test.cpp DEPS vantage::view_selection vantage::sim)
  target_compile_definitions(${unit}_test PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
