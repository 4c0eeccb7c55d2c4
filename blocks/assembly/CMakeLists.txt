target_sources(handsim_blocks PRIVATE environment_contact_force.cc indeg_amplifier.cc
  assembly_strategy.cc test_data_generator.cc)
