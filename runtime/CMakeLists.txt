# vantage::runtime: rings, latest-value slots, components and ports, the threaded and stepped
# executors, signals and timing control. Generic: nothing here knows about maps or robots.
vantage_add_library(runtime
  SOURCES
    src/cpu_affinity.cpp
    src/graph.cpp
    src/run_result.cpp
    src/stepped_executor.cpp
    src/stop_signal.cpp
    src/threaded_executor.cpp
    src/timing.cpp
  PUBLIC_DEPS Threads::Threads)

# vantage::testing: helpers for tests (heap-allocation counting).
add_subdirectory(testing)

vantage_add_executable(vantage_pipeline_demo
  SOURCES tools/pipeline_demo.cpp
  DEPS vantage::runtime)
