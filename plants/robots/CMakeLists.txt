# plants/robots: robots read from URDF descriptions (models/) as kinematic trees on Orocos KDL's
# spatial algebra, and the RigidBodyTreePlant that simulates them.
target_sources(handsim_plants PRIVATE robot_model.cc rigid_body_tree_plant.cc
                                      gravity_compensation.cc variable_stiffness_joints.cc
                                      free_body.cc fingertip_contact.cc bulb_in_socket.cc
                                      match_strike.cc fingertip_reach.cc)
target_include_directories(handsim_plants SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS}
                           ${urdfdom_INCLUDE_DIRS})
target_link_libraries(handsim_plants PRIVATE ${HANDSIM_OROCOS_KDL_LIBRARY}
                      ${HANDSIM_URDFDOM_MODEL_LIBRARY} ${HANDSIM_CONSOLE_BRIDGE_LIBRARY})
# RobotModelPath(): the source tree's models first (a build tree), then the installed copy.
target_compile_definitions(handsim_plants PRIVATE
  HANDSIM_ROBOT_MODELS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models"
  HANDSIM_ROBOT_MODELS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/handsim/robots")
