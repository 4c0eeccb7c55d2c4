target_sources(handsim_plants PRIVATE finger_motor.cc bolt_on_surface.cc)
