target_sources(handsim_blocks PRIVATE virtual_reference_model.cc gf_tuner.cc)
