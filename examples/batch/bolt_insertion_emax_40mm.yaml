# Paper 000's bolt insertion as a Monte Carlo for e_max = 40 mm (one of three files: 10, 25 and
# 40 mm): 500 hole positions uniform over the disc of radius e_max around the bolt's start (the
# robot's positioning error, Fig 4a), each searched, centred and penetrated by the strategy of
# section 2. Figures: success rate and time to insertion.
# Run with:  handsim batch examples/batch/bolt_insertion_emax_40mm.yaml --threads 2
# Output: out/batch_bolt_insertion_emax_40mm/summary.csv, one row per run.
#
# Uniform in a disc: the batch spec samples each parameter on its own, with no disc distribution.
# The diagram's "hole" block places the hole at distance disc_radius * sqrt(area_fraction) and
# angle bearing: area_fraction uniform in [0, 1] and bearing uniform in [0, 2 pi) give exactly the
# uniform distribution over the disc. hole.disc_radius must equal strategy.e_max (both set below,
# as one-value grids, so that each appears in summary.csv).

diagram: bolt_insertion
# [s]: the whole square path over the 40 mm disc takes about 45 s (10 squares) at the search speed of
# 0.04 m/s; the strategy gives up (status 4) at strategy.timeout, and the run ends 2 s later.
duration: 62.0
out: out/batch_bolt_insertion_emax_40mm
seed: 2026
grid:
  hole.disc_radius: [0.040]   # [m], = strategy.e_max
  strategy.e_max: [0.040]     # [m]
  strategy.timeout: [60.0]  # [s]
monte_carlo:
  samples: 500
  parameters:
    hole.area_fraction: {distribution: uniform, min: 0, max: 1}       # [1]
    hole.bearing: {distribution: uniform, min: 0, max: 6.283185307}   # [rad]
# step: 1, 2 search, 3 penetrate, 4 done; status: 0 search, 1 centring, 2 penetrating, 3 done,
# 4 failed. Success: final_step = 4 (equivalently final_status = 3); the success rate is the
# fraction of rows with final_step 4. time_to_insertion: when the step first reaches 4 (empty for
# a run that did not insert).
metrics:
  - {name: final_step, signal: step, kind: final}
  - {name: final_status, signal: status, kind: final}
  - {name: time_to_insertion, signal: step, kind: first-crossing, threshold: 3.5}
  - {name: peak_contact_force, signal: contact_force, kind: max}
  - {name: final_depth, signal: depth, kind: final}
