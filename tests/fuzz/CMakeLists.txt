# Fuzz targets (docs/fuzzing.md): one per input that comes from outside, each a
# fuzz_<name>.cpp defining LLVMFuzzerTestOneInput.
# - Every build links each with replay_main.cpp into fuzz_<name>_replay, and CTest replays the
#   committed seed corpus and the regression inputs (crashes found) through it.
# - With VANTAGE_FUZZ (the fuzz preset: clang, ASan, UBSan, libFuzzer's coverage) each also
#   becomes the libFuzzer binary fuzz_<name>; target vantage_fuzz_targets builds them all and
#   `make fuzz` runs them.
add_library(vantage_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(vantage_fuzz_support PUBLIC vantage::common)
target_include_directories(vantage_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                       ${PROJECT_SOURCE_DIR}/tests/testing)
target_compile_options(vantage_fuzz_support PRIVATE ${VANTAGE_WARNINGS})
if(VANTAGE_FUZZ)
  add_custom_target(vantage_fuzz_targets)
endif()

set(VANTAGE_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(VANTAGE_FUZZ_REGRESSIONS ${CMAKE_CURRENT_SOURCE_DIR}/regressions)

function(vantage_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  add_executable(fuzz_${name}_replay ${source} replay_main.cpp)
  target_link_libraries(fuzz_${name}_replay PRIVATE vantage_fuzz_support ${ARG_DEPS})
  target_compile_options(fuzz_${name}_replay PRIVATE ${VANTAGE_WARNINGS})
  add_test(NAME fuzz_${name}_replay
           COMMAND fuzz_${name}_replay ${VANTAGE_FUZZ_CORPUS}/${name}
                   ${VANTAGE_FUZZ_REGRESSIONS}/${name}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_${name}_replay PROPERTIES LABELS fuzz)
  if(VANTAGE_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_link_libraries(fuzz_${name} PRIVATE vantage_fuzz_support ${ARG_DEPS})
    target_compile_options(fuzz_${name} PRIVATE ${VANTAGE_WARNINGS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(vantage_fuzz_targets fuzz_${name})
  endif()
endfunction()

vantage_add_fuzz_target(run_config DEPS vantage::run_config)
vantage_add_fuzz_target(scene DEPS vantage::sim)
vantage_add_fuzz_target(obj DEPS vantage::common)
vantage_add_fuzz_target(ply DEPS vantage::common)
vantage_add_fuzz_target(urdf DEPS vantage::robot)
find_package(ZLIB REQUIRED)  # map_file builds files with valid checksums
vantage_add_fuzz_target(map_file DEPS vantage::mapping ZLIB::ZLIB)
vantage_add_fuzz_target(report DEPS vantage::report)
if(VANTAGE_WITH_DDS)
  vantage_add_fuzz_target(depth_image DEPS vantage::robot_io)
  vantage_add_fuzz_target(robot_state DEPS vantage::robot_io)
  vantage_add_fuzz_target(trajectory DEPS vantage::robot_io)
  add_executable(fuzz_make_seeds make_seeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE vantage_fuzz_support vantage::robot_io
                                                vantage::mapping ZLIB::ZLIB)
  target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/mapping)
  target_compile_options(fuzz_make_seeds PRIVATE ${VANTAGE_WARNINGS})
endif()
