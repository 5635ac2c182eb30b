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
