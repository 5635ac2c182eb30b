# sim/ unit tests; run from the repository root (scene files are read from config/scenes/).
foreach(unit scene depth_camera ground_truth render_tool scene_generator)
  vantage_add_test(sim_${unit}_test SOURCES ${unit}_test.cpp DEPS vantage::sim LABELS sim)
  target_compile_definitions(sim_${unit}_test PRIVATE
                             VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(sim_depth_camera_test PRIVATE vantage::testing)  # allocation counting

# The Simbody arm plant (its own library: sim_plant).
vantage_add_test(sim_arm_plant_test SOURCES arm_plant_test.cpp DEPS vantage::sim_plant LABELS sim)
target_compile_definitions(sim_arm_plant_test PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
