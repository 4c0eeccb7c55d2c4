handsim_add_tests(plants_tests mass_spring_damper_test.cc)
target_link_libraries(plants_tests PRIVATE handsim_plants)
target_sources(plants_tests PRIVATE berul_finger_model_test.cc berul_finger_test.cc
                                   berul_thumb_test.cc)
target_sources(plants_tests PRIVATE berul_contact_test.cc)
