# Table 15 of the dissertation: asymmetric involute gears, z = 12..19, tip width >= 0,
# Table 14 bounds, 2^17 Sobol designs per tooth count, NSGA-II, linear equal-weight MCDM.
name: table15_asymmetric
family: involute-asymmetric
teeth: {from: 12, to: 19}
constraints:
  tip_width_min: 0.0
  root_clearance_min: 0.0
  eps: 1.0e-4
  backlash_check: true
sobol:
  n_designs: 131072
nsga2:
  pop_size: 100
  generations: 150
  islands: 8
mcdm:
  method: linear
  weights: [0.5, 0.5]
seed: 1
n_jobs: 2
output: runs
