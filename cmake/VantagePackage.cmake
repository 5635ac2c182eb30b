# Install rules and the exported CMake package, so that an outside project can
#   find_package(vantage REQUIRED)  and  target_link_libraries(app PRIVATE vantage::runtime)
# after `cmake --install`. Called once, at the end of the top-level CMakeLists.txt, when every
# library target has registered itself through vantage_add_library().
include(CMakePackageConfigHelpers)

get_property(vantage_targets GLOBAL PROPERTY VANTAGE_LIBRARY_TARGETS)
install(TARGETS ${vantage_targets}
        EXPORT vantageTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(vantage_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
install(EXPORT vantageTargets NAMESPACE vantage:: DESTINATION ${vantage_cmake_dir})

set(VANTAGE_PACKAGE_WITH_DDS ${VANTAGE_WITH_DDS})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vantageConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/vantageConfig.cmake
                              INSTALL_DESTINATION ${vantage_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vantageConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vantageConfig.cmake
              ${PROJECT_BINARY_DIR}/vantageConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake
        DESTINATION ${vantage_cmake_dir})
