# A full-factorial sweep of the continuous mass-spring PID example: how the step-like sine
# tracking degrades with a heavier mass and softer proportional gain. 3 x 2 = 6 runs, no
# randomness. Run with:  handsim batch examples/batch/mass_spring_grid.yaml --threads 2
# Output: out/batch_msd_grid/summary.csv, one row per run:
#   run,plant.mass,controller.Kp,final_position,peak_force,rise,rms_velocity,status,error

# The registered diagram to run (`handsim list` shows them all). Required.
diagram: mass_spring_pid
# Simulated time of each run [s]. Optional; default: the diagram's own (4 s here).
duration: 2.0
# The integrator: cvode-bdf, cvode-adams, arkode-erk, rk4, rk2 or euler. Optional; default: the
# diagram's. rtol and atol (both > 0) are the adaptive integrators' tolerances, also optional.
integrator: cvode-bdf
rtol: 1.0e-6
atol: 1.0e-8
# Output directory (relative to the current directory); --out on the command line overrides it.
# It receives summary.csv, summary.journal (the resumable record of finished runs) and, with
# save_signals, runs/<id>/signals.csv.
out: out/batch_msd_grid
# true: also write each run's logged signals to <out>/runs/<id>/signals.csv. Optional; false.
save_signals: false
# Full factorial over these lists: the first key is the outer loop, the last varies fastest.
# Keys are dotted parameter paths (`handsim params mass_spring_pid` lists them); values are in
# the parameter's unit and are not clipped -- a value outside the parameter's range makes that
# run fail (status "failed", with the parameter's message) while the others go on.
grid:
  plant.mass: [0.5, 1.0, 2.0]      # [kg]
  controller.Kp: [1000, 2000]      # [N/m]
# One column of summary.csv per metric, computed from a logged signal of the diagram
# (setpoint, position, velocity, force here). `name` is the column name, `kind` one of:
#   final (last sample), min, max, abs-max (largest |value|), mean and rms (time-weighted with
#   the trapezoid rule), first-crossing (first time the signal rises through `threshold`,
#   interpolated between samples; empty if it never does -- `threshold` is only for this kind).
metrics:
  - {name: final_position, signal: position, kind: final}
  - {name: peak_force, signal: force, kind: abs-max}
  - {name: rise, signal: position, kind: first-crossing, threshold: 0.05}
  - {name: rms_velocity, signal: velocity, kind: rms}
