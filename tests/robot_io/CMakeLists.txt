vantage_add_test(robot_io_config_test SOURCES robot_io_config_test.cpp DEPS vantage::robot_io_config)
vantage_add_test(ros2_messages_test SOURCES ros2_messages_test.cpp DEPS vantage::robot_io)
vantage_add_test(state_buffer_test SOURCES state_buffer_test.cpp DEPS vantage::robot_io)
