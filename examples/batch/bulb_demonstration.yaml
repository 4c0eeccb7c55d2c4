# Paper 002's bulb demonstration (section V.C, Figs 11-12) as a Monte Carlo on all cores: the 10
# trials with varied resistance, the bulb's run and seating torques uniform +-40 % about the
# chosen 5 and 60 mN*m (thread wear, dust and the contact spring's preload differ from bulb to
# bulb), the demonstrator's grip the same in every trial. The study bulb_demonstration runs eq
# 13-14 on trials drawn from the same distributions (its own seed).
# Run with:  handsim batch examples/batch/bulb_demonstration.yaml --threads 2
# Output: out/batch_bulb_demonstration/summary.csv, one row per trial.
diagram: bulb_demonstration_trial
out: out/batch_bulb_demonstration
seed: 2002
monte_carlo:
  samples: 10
  parameters:
    bulb.run_torque: {distribution: uniform, min: 0.003, max: 0.007}   # [N*m]
    bulb.seat_torque: {distribution: uniform, min: 0.036, max: 0.084}  # [N*m]
metrics:
  - {name: final_angle, signal: angle, kind: final}
  - {name: peak_torque, signal: torque, kind: max}
  - {name: mean_torque, signal: torque, kind: mean}
