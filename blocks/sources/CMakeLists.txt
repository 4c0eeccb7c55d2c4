target_sources(handsim_blocks PRIVATE constant.cc)
