# plants/door: paper 001's test-bed door (a leaf on a hinge held shut by a magnet), the
# fingertips of a hand hooked on its handle bar, the bar as a palm-fixed hand sees it, and the
# outcome of each try.
target_sources(handsim_plants PRIVATE hinged_magnetic_door.cc handle_grasp.cc
                                      handle_in_palm_frame.cc door_try_monitor.cc)
