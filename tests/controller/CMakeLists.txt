vantage_add_test(run_config_test SOURCES run_config_test.cpp DEPS vantage::controller)
vantage_add_test(closed_loop_test SOURCES closed_loop_test.cpp DEPS vantage::controller)
set_tests_properties(${closed_loop_test_TESTS} PROPERTIES TIMEOUT 900)
