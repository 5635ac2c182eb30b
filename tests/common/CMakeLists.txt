vantage_add_test(geometry_test SOURCES geometry_test.cpp DEPS vantage::common)
vantage_add_test(camera_test SOURCES camera_test.cpp DEPS vantage::common)
vantage_add_test(yaml_reader_test SOURCES yaml_reader_test.cpp DEPS vantage::common)
vantage_add_test(file_io_test SOURCES file_io_test.cpp DEPS vantage::common)
