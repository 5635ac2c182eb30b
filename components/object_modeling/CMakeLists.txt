vantage_add_library(object_modeling
  SOURCES src/change_detection.cpp src/change_grid.cpp src/object_segmentation.cpp
          src/object_modeling_component.cpp
  PUBLIC_DEPS vantage::common vantage::mapping vantage::runtime)
