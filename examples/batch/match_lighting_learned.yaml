# Paper 004's match lighting (section 5.2, Table 1) with the learned elbow stiffness, as a Monte
# Carlo on all cores: per trial the matchbox's strip lies off where it was demonstrated by N(0,
# 2 mm) along its normal, and the match breaks at N(2.7 N, 16 %) (wood's bending strength varies
# by about 16 %: USDA Wood Handbook, Table 5-6). The same trials for match_lighting_high and
# match_lighting_low: change `diagram` (and `out`).
# Run with:  handsim batch examples/batch/match_lighting_learned.yaml --threads 2
# Output: out/batch_match_lighting_learned/summary.csv, one row per trial.
diagram: match_lighting_learned
out: out/batch_match_lighting_learned
seed: 2026
monte_carlo:
  samples: 200
  parameters:
    match.surface_offset: {distribution: normal, mean: 0, std: 0.002}   # [m]
    match.break_force: {distribution: normal, mean: 2.7, std: 0.432}   # [N]
# condition[1] lit, condition[2] broken (0 or 1) at the end: Table 1's class from the two; the
# rate of success is the fraction of rows with lit 1 and broken 0.
metrics:
  - {name: lit, signal: "condition[1]", kind: final}
  - {name: broken, signal: "condition[2]", kind: final}
  - {name: distance_struck, signal: "condition[0]", kind: final}
  - {name: peak_normal_force, signal: normal_force, kind: max}
