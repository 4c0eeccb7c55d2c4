target_sources(handsim_plants PRIVATE finger_motor.cc)
