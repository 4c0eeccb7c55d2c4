# plants/bullet: Bullet-backed contact geometry for continuous-time plants, a discrete-time
# rigid-body world, and the grooved bolt and keyed plate of paper 000.
target_sources(handsim_plants PRIVATE shape.cc bolt_plate_geometry.cc bullet_internal.cc
                                      contact_geometry.cc compliant_contact.cc compliant_contact_system.cc
                                      bullet_contact_force.cc bullet_bolt_contact.cc
                                      rigid_body_world.cc)

# Debian ships a single- and a double-precision Bullet. The BulletConfig.cmake that
# find_package(Bullet) loads names the single-precision libraries (BULLET_LIBRARIES) and gives
# BULLET_INCLUDE_DIR relative to BULLET_ROOT_DIR; plants/bullet uses the double-precision build
# (EPA converges to 1e-12 instead of 1e-4, which matters for penetrations of micrometres).
# Bullet stays private to handsim_plants: no installed header includes a Bullet header.
if(IS_ABSOLUTE "${BULLET_INCLUDE_DIR}")
  set(handsim_bullet_include "${BULLET_INCLUDE_DIR}")
else()
  set(handsim_bullet_include "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}")
endif()
set(handsim_bullet_libraries "")
foreach(lib BulletDynamics BulletCollision LinearMath)
  find_library(HANDSIM_BULLET_${lib}_LIBRARY NAMES ${lib}-float64
               HINTS "${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS}" REQUIRED)
  list(APPEND handsim_bullet_libraries "${HANDSIM_BULLET_${lib}_LIBRARY}")
endforeach()
target_include_directories(handsim_plants SYSTEM PRIVATE "${handsim_bullet_include}")
target_compile_definitions(handsim_plants PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_libraries(handsim_plants PRIVATE ${handsim_bullet_libraries})
