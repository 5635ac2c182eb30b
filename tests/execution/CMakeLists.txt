vantage_add_test(execution_test SOURCES execution_test.cpp DEPS vantage::execution vantage::testing)
