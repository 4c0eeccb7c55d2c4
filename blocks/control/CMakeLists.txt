target_sources(handsim_blocks PRIVATE pid_controller.cc discrete_pid_controller.cc
                                      cartesian_impedance_controller.cc joint_pd_controller.cc
                                      object_impedance_controller.cc pose_spring_damper.cc
                                      bulb_turn_supervisor.cc)
