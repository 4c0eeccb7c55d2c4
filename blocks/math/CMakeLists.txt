target_sources(handsim_blocks PRIVATE gain.cc)
target_sources(handsim_blocks PRIVATE sum.cc product.cc saturation.cc mux.cc demux.cc)
