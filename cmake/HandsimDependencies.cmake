# Every dependency of handsim, all from Debian packages (scripts/install-deps installs them).
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense
             sunlinsoldense sunnonlinsolfixedpoint)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(Bullet 3.24 REQUIRED)  # used by plants/bullet
if(HANDSIM_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
endif()
