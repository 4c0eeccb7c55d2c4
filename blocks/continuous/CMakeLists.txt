target_sources(handsim_blocks PRIVATE integrator.cc)
