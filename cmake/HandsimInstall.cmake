# install(EXPORT): a user project can find_package(handsim) and link handsim::framework.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS handsim_framework handsim_solvers handsim_blocks handsim_plants handsim_learning
                handsim_diagrams handsim_analysis handsim_testing handsim_warnings
        EXPORT handsimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handsim)
foreach(dir framework solvers blocks plants learning diagrams analysis testing)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handsim
          FILES_MATCHING PATTERN "*.h" PATTERN "CMakeLists.txt" EXCLUDE
          PATTERN "bullet_internal.h" EXCLUDE  # the one header that includes Bullet
          PATTERN "robot_model_impl.h" EXCLUDE  # the one that includes KDL
          PATTERN "models" EXCLUDE  # URDF data: installed below, under share/
          # The engine's internals (plan, solvers, the attorney to LeafSystem): not public API.
          PATTERN "internal" EXCLUDE)
endforeach()
# The robot descriptions (URDF) of plants/robots: RobotModelPath() finds them here when the
# source tree is gone.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/plants/robots/models/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/handsim/robots FILES_MATCHING PATTERN "*.urdf")
install(EXPORT handsimTargets NAMESPACE handsim:: FILE handsimTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handsim)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/handsimConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/handsimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handsim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/handsimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/handsimConfig.cmake
              ${PROJECT_BINARY_DIR}/handsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handsim)
