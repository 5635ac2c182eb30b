# robot/: the robot models that view selection, execution and a real controller share: the
# RobotModel interface, the free-flying camera, URDF serial arms (urdfdom reads the URDF; it stays
# a private dependency: no urdfdom type appears in the headers).
vantage_add_library(robot
  SOURCES src/free_flyer.cpp src/serial_chain.cpp src/serial_arm.cpp src/self_filter.cpp
  PUBLIC_DEPS vantage::common
  PRIVATE_DEPS urdfdom::urdfdom_model)
