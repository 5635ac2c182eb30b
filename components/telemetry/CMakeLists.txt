# Telemetry over Cyclone DDS (C API): IDL types compiled by idlc at build time, the hub that
# publishes them from rings, the subscriber behind `vantage telemetry`. See docs/telemetry.md.
# The `telemetry:` block of a run config needs no DDS: every build reads (and checks) it.
vantage_add_library(telemetry_config SOURCES src/telemetry_config.cpp
                    PUBLIC_DEPS vantage::common vantage::runtime)
if(NOT VANTAGE_WITH_DDS)
  return()
endif()

idlc_generate(TARGET vantage_telemetry_idl FILES vantage.idl WARNINGS no-implicit-extensibility)

vantage_add_library(telemetry
  SOURCES src/telemetry_hub.cpp src/telemetry_subscriber.cpp src/telemetry_command.cpp
          src/dds_support.cpp
  PUBLIC_DEPS vantage::telemetry_config vantage::runtime vantage::common Threads::Threads
  PRIVATE_DEPS CycloneDDS::ddsc $<BUILD_INTERFACE:vantage_telemetry_idl>)

# idlc's generated C is not ours: no -Werror on it.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/vantage.c PROPERTIES COMPILE_OPTIONS "-w")

# The standalone subscriber (bin/vantage_telemetry; the target has another name because
# vantage_telemetry is the library).
vantage_add_executable(vantage_telemetry_tool SOURCES tools/vantage_telemetry.cpp
                       DEPS vantage::telemetry)
set_target_properties(vantage_telemetry_tool PROPERTIES OUTPUT_NAME vantage_telemetry)
