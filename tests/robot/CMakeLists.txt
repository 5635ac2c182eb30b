# robot/ unit tests: the RobotModel conformance suite and each model's own tests. KDL (the
# kinematics reference of the arm tests) links into the tests only, its headers as SYSTEM.
foreach(unit free_flyer robot_model_conformance serial_chain serial_arm self_filter)
  vantage_add_test(robot_${unit}_test SOURCES ${unit}_test.cpp DEPS vantage::robot LABELS robot)
  target_compile_definitions(robot_${unit}_test PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(robot_serial_arm_test PRIVATE ${orocos_kdl_LIBRARIES})
target_include_directories(robot_serial_arm_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
