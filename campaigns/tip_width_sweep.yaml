# Figure 202 of the dissertation: Pareto fronts for z = 10..15 and several minimum tip widths
# (w_tip/m >= TW); one problem per (TW, z).
name: tip_width_sweep
family: involute-asymmetric
teeth: {from: 10, to: 15}
constraints:
  tip_width_min: [0.0, 0.1, 0.2, 0.3]
  backlash_check: true
sobol:
  n_designs: 65536
nsga2:
  pop_size: 100
  generations: 100
  islands: 6
seed: 1
n_jobs: 2
output: runs
