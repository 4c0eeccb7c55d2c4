target_sources(handsim_blocks PRIVATE constant.cc)
target_sources(handsim_blocks PRIVATE signal_generator.cc)
target_sources(handsim_blocks PRIVATE dgama_source.cc)
target_sources(handsim_blocks PRIVATE smooth_ramp.cc)
