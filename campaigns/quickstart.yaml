# A first look: three tooth counts of the Section 8.1 asymmetric involute problem with
# reduced Sobol and NSGA-II budgets (well under a minute on two cores).
name: quickstart
family: involute-asymmetric
teeth: [12, 14, 16]
constraints:
  tip_width_min: 0.0
  backlash_check: true
sobol:
  n_designs: 32768
nsga2:
  pop_size: 60
  generations: 100
  islands: 4
mcdm:
  method: linear
  weights: [0.5, 0.5]
seed: 1
n_jobs: 2
execution:
  backend: loky
  checkpoint_every: 25
output: runs
