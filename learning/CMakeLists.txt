# handsim::learning: learning from demonstration (papers 002 and 004) -- Gaussian mixtures by EM,
# Gaussian mixture regression (with the limited generalisation of paper 004's appendix), Cholesky
# stiffness vectors, Gaussian processes, stable dynamical systems (SEDS), stiffness from
# perturbation covariance and windowed impedance estimation, teaching-signal filters, and model
# files. A math library on Eigen; of the framework it uses only framework/csv (the CSV splitter
# shared by every reader of handsim's files), none of the engine. blocks/learning uses it.
add_library(handsim_learning
  band_pass_filter.cc
  cholesky_stiffness.cc
  covariance_stiffness.cc
  gaussian_mixture.cc
  gaussian_process.cc
  gmr.cc
  kmeans_init.cc
  model_io.cc
  signal_table.cc
  stable_ds.cc
  teaching_stiffness.cc
  validation.cc
  windowed_impedance.cc
)
add_library(handsim::learning ALIAS handsim_learning)
set_target_properties(handsim_learning PROPERTIES EXPORT_NAME learning POSITION_INDEPENDENT_CODE ON)
target_include_directories(handsim_learning PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handsim>)
# NLopt and nlohmann_json appear in no public header.
target_link_libraries(handsim_learning PUBLIC Eigen3::Eigen
                      PRIVATE handsim_warnings handsim_framework NLopt::nlopt nlohmann_json::nlohmann_json)
