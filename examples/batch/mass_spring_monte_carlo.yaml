# Robustness of the discrete (1 kHz) PID on the mass-spring plant: two masses, each with 50
# random plants and gains -- 2 x 50 = 100 runs, numbered grid point * 50 + sample. The draws
# depend only on (seed, run id, parameter), so the results are the same with any --threads and
# any number of MPI ranks, and a rerun after an interruption resumes where it stopped.
# Run with:  handsim batch examples/batch/mass_spring_monte_carlo.yaml
#       or:  mpirun -np 2 handsim batch examples/batch/mass_spring_monte_carlo.yaml

# The registered diagram to run. Required.
diagram: mass_spring_pid_discrete
# Simulated time of each run [s]. Optional; default: the diagram's.
duration: 1.0
# Output directory for summary.csv and summary.journal (relative to the current directory).
out: out/batch_msd_monte_carlo
# Base seed of the Monte Carlo draws (a non-negative integer). Optional; default 0. Another
# seed gives another sample; the same seed always the same one.
seed: 42
# Grid points; every Monte Carlo sample is combined with each of them.
grid:
  plant.mass: [1.0, 2.0]           # [kg]
monte_carlo:
  # Number of draws per grid point (>= 1).
  samples: 50
  # One distribution per parameter (dotted paths, values in the parameter's unit):
  #   uniform     {min, max}   -- evenly over [min, max]
  #   normal      {mean, std}  -- Gaussian (Box-Muller); may fall outside the parameter's range,
  #                               which makes that run fail rather than being clipped
  #   log-uniform {min, max}   -- evenly in log over [min, max], min > 0
  parameters:
    plant.damping: {distribution: uniform, min: 1, max: 5}                  # [N*s/m]
    plant.stiffness: {distribution: normal, mean: 100, std: 10}             # [N/m]
    controller.Ki: {distribution: log-uniform, min: 1000, max: 10000}       # [N/(m*s)]
# Metrics: see mass_spring_grid.yaml for every kind.
metrics:
  - {name: final_position, signal: position, kind: final}
  - {name: mean_position, signal: position, kind: mean}
  - {name: min_position, signal: position, kind: min}
  - {name: max_position, signal: position, kind: max}
  - {name: peak_force, signal: force, kind: abs-max}
  - {name: rise, signal: position, kind: first-crossing, threshold: 0.05}
