# sim/ unit tests; run from the repository root (scene files are read from config/scenes/).
foreach(unit mesh scene ray_caster depth_camera free_flyer robot_model_conformance ground_truth
             render_tool)
  vantage_add_test(sim_${unit}_test SOURCES ${unit}_test.cpp DEPS vantage::sim LABELS sim)
  target_compile_definitions(sim_${unit}_test PRIVATE
                             VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
