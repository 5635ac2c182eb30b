# Unit and concurrency tests of vantage::runtime. Tests labelled `concurrency` are the ones CI
# runs under ThreadSanitizer (`ctest -L concurrency` in the tsan preset).
vantage_add_test(spsc_ring_test SOURCES spsc_ring_test.cpp
                 DEPS vantage::runtime vantage::testing LABELS concurrency)
vantage_add_test(latest_slot_test SOURCES latest_slot_test.cpp
                 DEPS vantage::runtime vantage::testing LABELS concurrency)
vantage_add_test(graph_builder_test SOURCES graph_builder_test.cpp DEPS vantage::runtime
                 LABELS concurrency)
vantage_add_test(threaded_executor_test SOURCES threaded_executor_test.cpp DEPS vantage::runtime
                 LABELS concurrency)
vantage_add_test(stepped_executor_test SOURCES stepped_executor_test.cpp DEPS vantage::runtime
                 LABELS concurrency)
vantage_add_test(duration_estimator_test SOURCES duration_estimator_test.cpp
                 DEPS vantage::runtime)
vantage_add_test(plan_length_limit_test SOURCES plan_length_limit_test.cpp DEPS vantage::runtime)
vantage_add_test(plan_queue_test SOURCES plan_queue_test.cpp DEPS vantage::runtime)
vantage_add_test(cpu_affinity_test SOURCES cpu_affinity_test.cpp DEPS vantage::runtime)

# An outside CMake project (tests/install_consumer) must find_package(vantage) after
# `cmake --install` of this build, link vantage::runtime, build and run.
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DVANTAGE_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/install_consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 300)
