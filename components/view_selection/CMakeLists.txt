vantage_add_library(view_selection
  SOURCES src/view_target.cpp src/valuation.cpp src/free_space_grid.cpp src/info_gain_valuation.cpp
          src/traversal_cost_valuation.cpp src/info_traversal_valuation.cpp src/planner.cpp
          src/path_planner.cpp src/view_selector.cpp src/view_selection_component.cpp
  PUBLIC_DEPS vantage::common vantage::sim vantage::mapping vantage::runtime)
