# sim/: what only a simulation has: scenes and their loader, the Embree depth camera, ground truth.
vantage_add_library(sim
  SOURCES src/scene.cpp src/depth_camera.cpp src/ground_truth.cpp src/render_tool.cpp
          src/scene_generator.cpp
  PUBLIC_DEPS vantage::common vantage::robot embree TBB::tbb)

vantage_add_executable(vantage_render SOURCES tools/vantage_render.cpp DEPS vantage::sim)

# The Simbody plant of a URDF arm. Its translation units include Simbody, whose Debian build
# changes class layouts on NDEBUG: compile them with -UNDEBUG (here only, not in callers; the
# public header includes no Simbody header). Imported targets' include dirs are SYSTEM, so
# Simbody's -Warray-bounds false positives do not trip -Werror.
vantage_add_library(sim_plant
  SOURCES src/arm_plant.cpp
  PUBLIC_DEPS vantage::common vantage::robot
  PRIVATE_DEPS SimTKsimbody SimTKmath SimTKcommon)
target_compile_options(vantage_sim_plant PRIVATE -UNDEBUG)
# Simbody 3.7's index types (SimTK_DEFINE_UNIQUE_INDEX_TYPE) compare ambiguously under C++20's
# reversed operator== candidates, inside its own headers: the Simbody TU is C++17 (its
# interface, arm_plant.hpp, is plain C++17 too; libstdc++ links -std modes together).
set_source_files_properties(src/arm_plant.cpp TARGET_DIRECTORY vantage_sim_plant
                            PROPERTIES COMPILE_OPTIONS -std=c++17)
