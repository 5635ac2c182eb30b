vantage_add_library(view_selection
  SOURCES src/view_target.cpp src/valuation.cpp src/free_space_grid.cpp src/info_gain_valuation.cpp
          src/traversal_cost_valuation.cpp src/info_traversal_valuation.cpp src/frontier_clusters.cpp
          src/tour.cpp src/global_tour_valuation.cpp src/planner.cpp
          src/path_planner.cpp src/joint_space_path_planner.cpp src/view_selector.cpp src/changed_distance.cpp
          src/view_selection_component.cpp
  PUBLIC_DEPS vantage::common vantage::robot vantage::mapping vantage::object_modeling vantage::runtime)
# OMPL (RRT-Connect for arms): no imported targets; only its own include directory, as SYSTEM
# (OMPL_INCLUDE_DIRS also lists /usr/include, which must not become a system directory).
find_package(ompl REQUIRED)
target_include_directories(vantage_view_selection SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(vantage_view_selection PRIVATE ${OMPL_LIBRARIES})
