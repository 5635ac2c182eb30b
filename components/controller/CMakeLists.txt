# The run config (config/*.yaml, docs/config.md), read by `vantage` and by vantage_controller.
# The controller links no sim/ code: the sim structs a run config holds (the camera's noise model,
# the arm plant's gains) are plain values, so only sim's headers are needed.
vantage_add_library(run_config
  SOURCES src/run_config.cpp src/robot_from_config.cpp src/component_configs.cpp
  PUBLIC_DEPS vantage::common vantage::runtime vantage::robot vantage::mapping vantage::object_modeling vantage::view_selection
              vantage::telemetry_config vantage::robot_io_config)
target_include_directories(vantage_run_config PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sim/include>)
if(VANTAGE_WITH_DDS)
  target_compile_definitions(vantage_run_config PRIVATE VANTAGE_WITH_DDS=1)  # telemetry.enabled
endif()

# report.html and the plots (controller/report.hpp, plot_svg.hpp): no sim/ code, for
# vantage_controller's results too. The viewer and the style sheet are compiled in
# (report_assets.hpp.in); editing them reruns the configure step.
vantage_add_library(report SOURCES src/report.cpp src/plot_svg.cpp PUBLIC_DEPS vantage::common)
set(report_assets ${CMAKE_CURRENT_SOURCE_DIR}/report/viewer.js
                  ${CMAKE_CURRENT_SOURCE_DIR}/report/report.css)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${report_assets})
file(READ report/viewer.js VANTAGE_REPORT_VIEWER_JS)
file(READ report/report.css VANTAGE_REPORT_CSS)
configure_file(src/report_assets.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.hpp
               @ONLY)
target_include_directories(vantage_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

vantage_add_library(controller
  SOURCES src/closed_loop.cpp src/results.cpp src/run_command.cpp
          src/experiment_suite.cpp src/experiment_report.cpp src/experiment_command.cpp
          src/robot_setup.cpp src/object_evaluation.cpp src/coverage_tracker.cpp src/oracle.cpp
  PUBLIC_DEPS vantage::report vantage::run_config vantage::runtime vantage::sim vantage::sim_plant vantage::robot vantage::mapping
              vantage::object_modeling vantage::view_selection
              vantage::execution vantage::telemetry_config vantage::robot_io_config)
if(VANTAGE_WITH_DDS)
  target_link_libraries(vantage_controller PUBLIC vantage::telemetry vantage::robot_io)
  # `vantage sim_robot`: the simulated robot behind robot_io's DDS topics.
  target_sources(vantage_controller PRIVATE src/sim_robot.cpp)
  target_compile_definitions(vantage_controller PRIVATE VANTAGE_WITH_DDS=1)
endif()

# The embedded robot controller binary. CLI11 is slow to include: it stays in this one file.
vantage_add_executable(vantage SOURCES src/main.cpp DEPS vantage::controller CLI11::CLI11)
if(VANTAGE_WITH_DDS)
  target_compile_definitions(vantage PRIVATE VANTAGE_WITH_DDS=1)
endif()
install(TARGETS vantage RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
