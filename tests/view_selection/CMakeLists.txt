vantage_add_test(view_target_test SOURCES view_target_test.cpp DEPS vantage::view_selection)
vantage_add_test(planner_test SOURCES planner_test.cpp DEPS vantage::view_selection)
vantage_add_test(view_selector_test SOURCES view_selector_test.cpp DEPS vantage::view_selection)
vantage_add_test(path_planner_test SOURCES path_planner_test.cpp DEPS vantage::view_selection)
