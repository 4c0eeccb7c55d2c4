# handsim::solvers: general numerical solvers on Eigen that the blocks and plants share (bounded
# least squares, a box-constrained Levenberg-Marquardt, a global search over a box). No framework
# dependency.
add_library(handsim_solvers box_constrained_least_squares.cc global_box_search.cc)
add_library(handsim::solvers ALIAS handsim_solvers)
set_target_properties(handsim_solvers PROPERTIES EXPORT_NAME solvers POSITION_INDEPENDENT_CODE ON)
target_include_directories(handsim_solvers PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handsim>)
# NLopt (the global search) appears in no public header.
target_link_libraries(handsim_solvers PUBLIC Eigen3::Eigen PRIVATE handsim_warnings NLopt::nlopt)
