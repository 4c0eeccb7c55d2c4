target_sources(handsim_plants PRIVATE finger_motor.cc bolt_on_surface.cc three_finger_hand.cc
               three_finger_bolt_grasp.cc)
