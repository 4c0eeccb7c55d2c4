# handsim_batch: batch runs of a registered diagram (grid x Monte Carlo), used by `handsim batch`.
add_library(handsim_batch STATIC batch.cc spec.cc sampling.cc metrics.cc journal.cc progress.cc)
target_include_directories(handsim_batch PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(handsim_batch PUBLIC handsim_diagrams PRIVATE yaml-cpp Threads::Threads
                      handsim_warnings)
if(HANDSIM_WITH_MPI)
  target_link_libraries(handsim_batch PRIVATE MPI::MPI_CXX)
  target_compile_definitions(handsim_batch PRIVATE HANDSIM_WITH_MPI=1)
endif()
