# An outside project using an installed Vantage: find_package(vantage), link vantage::runtime.
cmake_minimum_required(VERSION 3.25)
project(vantage_install_consumer LANGUAGES C CXX)
find_package(vantage REQUIRED)
add_executable(vantage_install_consumer main.cpp)
target_link_libraries(vantage_install_consumer PRIVATE vantage::runtime)
