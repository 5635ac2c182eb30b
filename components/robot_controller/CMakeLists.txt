# vantage_controller, the embedded robot controller (docs/robot_io.md): mapping, object modeling,
# view selection and execution driving a robot over DDS. Robot-side code only: it links no sim/
# code (robot_controller_links_no_sim checks the binary).
if(NOT VANTAGE_WITH_DDS)
  return()
endif()
vantage_add_library(robot_controller SOURCES src/robot_controller.cpp
  PUBLIC_DEPS vantage::run_config vantage::runtime vantage::robot vantage::mapping
              vantage::object_modeling vantage::view_selection vantage::execution
              vantage::robot_io vantage::report)
# The binary is vantage_controller (the target name vantage_controller is the `vantage` CLI's
# library, components/controller).
vantage_add_executable(vantage_controller_bin SOURCES src/main.cpp
  DEPS vantage::robot_controller CLI11::CLI11)
set_target_properties(vantage_controller_bin PROPERTIES OUTPUT_NAME vantage_controller)
install(TARGETS vantage_controller_bin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
