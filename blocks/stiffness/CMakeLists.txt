target_sources(handsim_blocks PRIVATE achievable_stiffness.cc grasp_stiffness.cc stiffness_adaptation.cc stiffness_decoupling.cc stiffness_subsystem.cc
                                      task_stiffness.cc task_oriented_setting.cc
                                      finger_stiffness_capability.cc)
