# Every dependency of handsim, all from Debian packages (scripts/install-deps installs them).
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense
             sunlinsoldense sunnonlinsolfixedpoint)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(Bullet 3.24 REQUIRED)  # used by plants/bullet
# learning/: constrained optimisation (GP hyperparameters, windowed impedance under bounds, SEDS).
find_package(NLopt 2.7 REQUIRED)
if(HANDSIM_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
endif()
# The handsim command (apps/handsim) and batches (analysis/): command line, run configs and batch
# specs, run.json.
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
option(HANDSIM_WITH_MPI "Build handsim batch with MPI (runs sharded over ranks)" ON)
if(HANDSIM_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
