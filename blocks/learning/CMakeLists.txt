# Run-time evaluation of learned models (handsim::learning) inside a diagram.
target_sources(handsim_blocks PRIVATE gmr_block.cc stable_ds_block.cc perturbation_interface.cc
                                      ds_motion_generator.cc workspace_monitor.cc
                                      gaussian_process_source.cc)
target_link_libraries(handsim_blocks PUBLIC handsim_learning)
