# Telemetry tests. Every test that touches DDS points CYCLONEDDS_URI at config/dds/loopback.xml
# itself (test_support.hpp), so none needs a network; each process picks its own DDS domain.
set(telemetry_test_defs
    VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VANTAGE_TELEMETRY_TOOL="$<TARGET_FILE:vantage_telemetry_tool>")

vantage_add_test(telemetry_config_test SOURCES telemetry_config_test.cpp DEPS vantage::telemetry
                 LABELS telemetry)

vantage_add_test(telemetry_hub_test SOURCES telemetry_hub_test.cpp
                 DEPS vantage::telemetry CycloneDDS::ddsc LABELS telemetry)
target_compile_definitions(telemetry_hub_test PRIVATE ${telemetry_test_defs})

vantage_add_test(telemetry_command_test SOURCES telemetry_command_test.cpp
                 DEPS vantage::telemetry LABELS telemetry)
target_compile_definitions(telemetry_command_test PRIVATE ${telemetry_test_defs})
add_dependencies(telemetry_command_test vantage_telemetry_tool)
