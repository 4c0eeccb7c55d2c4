# Every dependency of handsim, all from Debian packages (scripts/install-deps installs them).
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense
             sunlinsoldense sunnonlinsolfixedpoint)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(Bullet 3.24 REQUIRED)  # used by plants/bullet
# learning/: constrained optimisation (GP hyperparameters, windowed impedance under bounds, SEDS).
find_package(NLopt 2.7 REQUIRED)
# plants/robots: URDF robot descriptions (urdfdom, with console_bridge for its messages) and
# Orocos KDL's spatial algebra. Both stay private to handsim_plants (no installed header includes
# them). KDL's config gives only a library name and no imported target: find its full path.
find_package(orocos_kdl 1.5 REQUIRED)
find_library(HANDSIM_OROCOS_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl REQUIRED)
# urdfdom's config lists console_bridge as an imported target, which a static handsim_plants
# would pass on to every consumer of the installed package: link the libraries by full path.
find_package(urdfdom REQUIRED)
find_library(HANDSIM_URDFDOM_MODEL_LIBRARY NAMES urdfdom_model REQUIRED)
find_library(HANDSIM_CONSOLE_BRIDGE_LIBRARY NAMES console_bridge REQUIRED)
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
