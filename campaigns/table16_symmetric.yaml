# Table 16 of the dissertation: symmetric involute gears (alpha_c = alpha_d, rho_c = rho_d),
# z = 12..19, tip width >= 0.
name: table16_symmetric
family: involute-symmetric
teeth: {from: 12, to: 19}
constraints:
  tip_width_min: 0.0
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
