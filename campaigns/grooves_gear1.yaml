# Relief grooves of Section 8.3's Gear 1 (Table 18, dual flank at 35 mm) optimised by the
# simulator: the RMS of the delivery flow ripple and the peak chamber pressure at 2000 rpm /
# 200 bar, VT, as campaigns/simulations/gear1-grooves.yaml (whose Section 4.4 layout
# gear1-section8.3 is the baseline). Free delivery and suction grooves (six variables,
# two more for the notches), so the symmetry of the result is an outcome, not an assumption
# (Section 8.3: dual flank -> symmetric grooves). Sized to finish within 15 minutes on two
# cores: the search runs on a
# 728-step grid, one revolution per candidate from the baseline's periodic state; the picks
# are re-simulated on the file's 1456-step grid from a cold start.
name: grooves_gear1
problem: grooves
description: "Section 8.3 Gear 1: relief grooves by simulation (RMS flow ripple, peak pressure)"
simulation: simulations/gear1-grooves.yaml
# the pre-compression notches at the delivery-side casing edges (notch_length, notch_width)
# join the six groove variables: the delivery-flow RMS at 200 bar is dominated by the step
# pressurization of each space as its radial passage opens, which the mesh grooves cannot reach
variables: {symmetry: free, faces: same, backflow: false, notch: true}
objectives: [flow_ripple_rms_lpm, max_chamber_pressure_bar]
constraints:
  - min_chamber_pressure_bar >= baseline - 0.05
  - volumetric_efficiency >= baseline - 0.01
  - short_circuit_mm2 <= 0.001
# one revolution per candidate from the baseline's periodic state: on Gear 1 it gave the RMS
# within 0.5 % and eta_v within 1e-4 of the periodic values (the peak pressure within 12 %)
search: {initial: 8, pop_size: 6, generations: 3, steps: 728, min_revolutions: 1,
         max_revolutions: 1, seed_etas: [0.25, 0.5]}
final: {count: 2}
mcdm: {method: linear, weights: [0.7, 0.3]}
seed: 1
n_jobs: 2
output: runs
