vantage_add_library(execution
  SOURCES src/execution.cpp
  PUBLIC_DEPS vantage::runtime vantage::robot vantage::view_selection)
