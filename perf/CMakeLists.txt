# Google Benchmark binaries; each ends its output with `summary: <key> = <value>` lines.
# bench_runtime only needs the runtime (and Boost.Lockfree as its peer), so it builds in every
# configuration, including the concurrency-only one; the others go in the guard below.
find_package(Boost REQUIRED)
vantage_add_executable(bench_runtime
  SOURCES bench_runtime.cpp
  DEPS vantage::runtime benchmark::benchmark Boost::headers)

if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY)
  # Simulated depth camera: a 640 x 480 SIMENV2 frame on one and two threads; ground truth.
  vantage_add_executable(bench_sim SOURCES bench_sim.cpp DEPS vantage::sim benchmark::benchmark)
  target_compile_definitions(bench_sim PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Telemetry: report cost on the component's thread, and publish -> receive latency to a forked
# subscriber process on the loopback DDS profile.
if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY AND VANTAGE_WITH_DDS)
  vantage_add_executable(bench_telemetry SOURCES bench_telemetry.cpp DEPS vantage::telemetry)
  target_compile_definitions(bench_telemetry PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Mapping: integration of recorded SIMENV1 frames at 2 cm vs OctoMap insertPointCloud on the same
# frames; full and incremental meshing; map memory.
if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY)
  find_package(octomap REQUIRED)
  vantage_add_executable(bench_mapping SOURCES bench_mapping.cpp DEPS vantage::mapping vantage::sim
                         ${OCTOMAP_LIBRARIES})
  target_include_directories(bench_mapping SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_compile_definitions(bench_mapping PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# View selection: one update's breakdown on a partially explored SIMENV1 map (the closed loop,
# modeled timing), and the interpolation planner vs OMPL's RRTConnect on the same pairs. Only
# OMPL's own include directory goes on the path (as SYSTEM): OMPL_INCLUDE_DIRS also lists
# /usr/include, which must not become a system directory ahead of the compiler's own.
if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY)
  find_package(ompl REQUIRED)
  vantage_add_executable(bench_view_selection SOURCES bench_view_selection.cpp
                         DEPS vantage::controller benchmark::benchmark ${OMPL_LIBRARIES})
  target_include_directories(bench_view_selection SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
  target_compile_definitions(bench_view_selection PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Robot: the URDF arm's FK and IK (camera position + optical axis, roll free) on WAM poses along
# a random walk, side by side with KDL's ChainIkSolverPos_LMA (full 6-D pose) on the same poses.
if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY)
  vantage_add_executable(bench_robot SOURCES bench_robot.cpp
                         DEPS vantage::robot benchmark::benchmark ${orocos_kdl_LIBRARIES})
  target_include_directories(bench_robot SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_compile_definitions(bench_robot PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Object modeling: geodesic distances on the SIMENV2 map mesh at 2 cm from the moved objects'
# surface triangles, the heat method (CHOLMOD) vs Dijkstra over mesh edges on the same mesh.
if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY)
  vantage_add_executable(bench_object_modeling SOURCES bench_object_modeling.cpp
                         DEPS vantage::object_modeling vantage::sim benchmark::benchmark)
  target_compile_definitions(bench_object_modeling PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The controller's latencies in one closed-loop run against `vantage sim_robot` in another process
# (loopback DDS): frame -> snapshot -> plan, execution jitter, the runtime's wake-up under load.
if(NOT VANTAGE_CONCURRENCY_TESTS_ONLY AND VANTAGE_WITH_DDS)
  vantage_add_executable(bench_controller SOURCES bench_controller.cpp
                         DEPS vantage::robot_controller)
  target_include_directories(bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/tests/testing)
  target_compile_definitions(bench_controller PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             VANTAGE_BINARY="$<TARGET_FILE:vantage>")
  add_dependencies(bench_controller vantage)
endif()
