# Paper 000's bolt insertion as a Monte Carlo: 500 hole positions uniform over the disc of radius
# e_max around the bolt's start (the robot's positioning error, Fig 4a), each searched, centred and
# penetrated by the strategy of section 2: success rate and time to insertion.
# Run with:  handsim batch examples/batch/bolt_insertion_monte_carlo.yaml --threads 2
# Output: out/batch_bolt_insertion/summary.csv, one row per run.
#
# Uniform in a disc: the batch spec samples each parameter on its own (uniform, normal,
# log-uniform), with no disc distribution. The diagram's "hole" block therefore places the hole at
# distance disc_radius * sqrt(area_fraction) and angle bearing: area_fraction uniform in [0, 1] and
# bearing uniform in [0, 2 pi) give exactly the uniform distribution over the disc (the area
# inside radius r is proportional to r^2). hole.disc_radius must equal strategy.e_max (both
# 0.025 m here); for another e_max set both (one file per e_max, since a grid varies each key
# independently).

diagram: bolt_insertion
# [s]: the whole square path over the 2.5 cm disc takes about 23 s at 0.04 m/s; the strategy
# gives up (status 4) at its timeout of 38 s.
duration: 40.0
out: out/batch_bolt_insertion
seed: 2026
grid:
  hole.disc_radius: [0.025]   # [m], = strategy.e_max
  strategy.e_max: [0.025]     # [m]
monte_carlo:
  samples: 500
  parameters:
    hole.area_fraction: {distribution: uniform, min: 0, max: 1}       # [1]
    hole.bearing: {distribution: uniform, min: 0, max: 6.283185307}   # [rad]
# step: 1, 2 search, 3 penetrate, 4 done; status: 0 search, 1 centring, 2 penetrating, 3 done,
# 4 failed. success: final_step = 4 (equivalently final_status = 3). time_to_insertion: when the
# step first reaches 4 (empty for a run that did not insert).
metrics:
  - {name: final_step, signal: step, kind: final}
  - {name: final_status, signal: status, kind: final}
  - {name: time_to_insertion, signal: step, kind: first-crossing, threshold: 3.5}
  - {name: peak_contact_force, signal: contact_force, kind: max}
  - {name: final_depth, signal: depth, kind: final}
