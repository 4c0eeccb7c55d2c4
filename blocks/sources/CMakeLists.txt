target_sources(handsim_blocks PRIVATE constant.cc)
target_sources(handsim_blocks PRIVATE signal_generator.cc)
