target_sources(handsim_blocks PRIVATE logger.cc signal_log.cc signal_statistics.cc)
