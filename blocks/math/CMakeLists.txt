target_sources(handsim_blocks PRIVATE gain.cc)
