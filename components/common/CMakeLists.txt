vantage_add_library(common
  SOURCES src/geometry.cpp src/camera.cpp src/yaml_reader.cpp src/file_io.cpp
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp
  PRIVATE_DEPS PNG::PNG)
