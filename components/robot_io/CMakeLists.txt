# Robot I/O over DDS with ROS 2's wire types (ros2_msgs.idl, compiled by idlc at build time): the
# messages vantage_controller and `vantage sim_robot` exchange, readable by ROS 2 nodes on the
# same domain. See docs/robot_io.md.
# The `robot_io:` block of a run config needs no DDS: every build reads (and checks) it.
vantage_add_library(robot_io_config SOURCES src/robot_io_config.cpp PUBLIC_DEPS vantage::common)
if(NOT VANTAGE_WITH_DDS)
  return()
endif()

idlc_generate(TARGET vantage_ros2_msgs_idl FILES ros2_msgs.idl WARNINGS no-implicit-extensibility)

vantage_add_library(robot_io
  SOURCES src/ros2_messages.cpp src/state_buffer.cpp src/dds_io.cpp src/robot_link.cpp
          src/viewer_messages.cpp src/dds_security.cpp
  PUBLIC_DEPS vantage::robot_io_config vantage::common vantage::robot vantage::telemetry
              vantage::runtime vantage::execution vantage::mapping
              CycloneDDS::ddsc
  PRIVATE_DEPS $<BUILD_INTERFACE:vantage_ros2_msgs_idl>)
# The public header includes the generated ros2_msgs.h.
target_include_directories(vantage_robot_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ros2_msgs.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# idlc's generated C is not ours: no -Werror on it.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/ros2_msgs.c PROPERTIES COMPILE_OPTIONS "-w")
