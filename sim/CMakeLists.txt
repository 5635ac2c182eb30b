# sim/: scenes and their loader, the Embree depth camera, robot models, ground truth.
vantage_add_library(sim
  SOURCES src/mesh.cpp src/scene.cpp src/ray_caster.cpp src/depth_camera.cpp
          src/free_flyer.cpp src/ground_truth.cpp src/render_tool.cpp
  PUBLIC_DEPS vantage::common embree TBB::tbb
  PRIVATE_DEPS tinyobjloader::tinyobjloader)

vantage_add_executable(vantage_render SOURCES tools/vantage_render.cpp DEPS vantage::sim)
