target_sources(handsim_blocks PRIVATE artificial_skin.cc slip_detector.cc)
