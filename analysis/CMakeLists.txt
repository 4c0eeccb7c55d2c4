# handsim::analysis: batches of runs of a registered diagram (grid x seeded Monte Carlo, threads
# or MPI, journal and resume, metrics), as a library so that a user's C++ program can run a batch
# too; `handsim batch` is a thin front end to it (Drake keeps its monte_carlo in systems/analysis).
add_library(handsim_analysis batch.cc spec.cc sampling.cc metrics.cc journal.cc progress.cc
                             run_id_set.cc run_cursor.cc yaml_brackets.cc)
add_library(handsim::analysis ALIAS handsim_analysis)
set_target_properties(handsim_analysis PROPERTIES EXPORT_NAME analysis POSITION_INDEPENDENT_CODE ON)
find_package(Threads REQUIRED)
target_link_libraries(handsim_analysis PUBLIC handsim_diagrams
                      PRIVATE yaml-cpp Threads::Threads handsim_warnings)
if(HANDSIM_WITH_MPI)
  target_link_libraries(handsim_analysis PRIVATE MPI::MPI_CXX)
  target_compile_definitions(handsim_analysis PRIVATE HANDSIM_WITH_MPI=1)
endif()
