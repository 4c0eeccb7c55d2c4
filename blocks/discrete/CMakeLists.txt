target_sources(handsim_blocks PRIVATE zero_order_hold.cc)
