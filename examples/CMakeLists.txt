# Example programs. examples/consumer is a separate project (built
# against the installed package by scripts/check), not part of this build.
add_executable(mass_spring_pid mass_spring_pid.cc)
target_link_libraries(mass_spring_pid PRIVATE handsim_diagrams handsim_warnings)
