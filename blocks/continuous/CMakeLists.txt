target_sources(handsim_blocks PRIVATE integrator.cc linear_system.cc transfer_function.cc
               derivative.cc)
