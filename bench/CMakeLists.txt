# Benchmarks: each prints its figure as its last line, name=value. Not part of the tests.
add_executable(engine_overhead engine_overhead.cc)
target_link_libraries(engine_overhead PRIVATE handsim_blocks handsim_warnings
                      SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)

add_executable(batch_scaling batch_scaling.cc)
target_link_libraries(batch_scaling PRIVATE handsim_analysis handsim_warnings)
if(TARGET handsim)
  add_executable(cli_overhead cli_overhead.cc)
  target_link_libraries(cli_overhead PRIVATE handsim_warnings)
  target_compile_definitions(cli_overhead PRIVATE HANDSIM_EXE="$<TARGET_FILE:handsim>")
  add_dependencies(cli_overhead handsim)
endif()

add_executable(ismc_grasp ismc_grasp.cc)
target_link_libraries(ismc_grasp PRIVATE handsim_diagrams handsim_warnings)

# plants/bullet: cost of one bolt/plate contact query and a Bullet bolt insertion's realtime factor.
add_executable(bullet_contact bullet_contact.cc)
target_link_libraries(bullet_contact PRIVATE handsim_diagrams handsim_warnings)

# paper 000: the 500-run bolt_insertion Monte Carlo through the batch library (runs_per_second).
add_executable(bolt_batch bolt_batch.cc)
target_link_libraries(bolt_batch PRIVATE handsim_analysis handsim_warnings)

# learning/: EM on paper 004's 9-D model (10,000 points, K = 2) and GMR queries per second.
add_executable(learning_bench learning.cc)
target_link_libraries(learning_bench PRIVATE handsim_learning handsim_warnings)

# plants/robots: the KUKA LWR 4 under 1 kHz Cartesian impedance for 60 s (realtime_factor).
add_executable(arm_impedance arm_impedance.cc)
target_link_libraries(arm_impedance PRIVATE handsim_diagrams handsim_warnings)

# plants/robots: three Allegro fingers holding a free sphere for 10 s (realtime_factor).
add_executable(allegro_grasp allegro_grasp.cc)
target_link_libraries(allegro_grasp PRIVATE handsim_diagrams handsim_warnings)

# framework: a ring of Integrator + Sum stages at 2k, 20k and 200k blocks; growth exponents of
# construction, Build() and stepping (build_exponent).
add_executable(diagram_scale diagram_scale.cc)
target_link_libraries(diagram_scale PRIVATE handsim_blocks handsim_warnings)

# paper 001: the whole Table I study (door_table: both methods, four door forces, every try).
add_executable(door_table door_table.cc)
target_link_libraries(door_table PRIVATE handsim_diagrams handsim_warnings)

# paper 004: the pouring task's autonomous run (WAM, impedance at 500 Hz, GMR each sample).
add_executable(teaching teaching.cc)
target_link_libraries(teaching PRIVATE handsim_diagrams handsim_warnings)
