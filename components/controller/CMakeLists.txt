vantage_add_library(controller
  SOURCES src/run_config.cpp src/closed_loop.cpp src/results.cpp src/run_command.cpp
  PUBLIC_DEPS vantage::runtime vantage::sim vantage::mapping vantage::view_selection
              vantage::execution)

# The embedded robot controller binary. CLI11 is slow to include: it stays in this one file.
vantage_add_executable(vantage SOURCES src/main.cpp DEPS vantage::controller CLI11::CLI11)
install(TARGETS vantage RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
