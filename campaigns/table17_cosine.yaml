# Table 17 of the dissertation (Section 8.2): cosine-rack gears, z = 8..17, one variable
# beta = A/m per tooth count between Eq 57 (contact ratio) and Eq 49 (no cusp at the tip).
# Both objectives fall as beta grows, so each front is one design at the upper bound; the MCDM
# weights put everything on the flow non-uniformity (Eq 308), as Table 17 does.
name: table17_cosine
family: cosine
teeth: {from: 8, to: 17}
sobol:
  n_designs: 64
nsga2:
  pop_size: 16
  generations: 10
  islands: 1
mcdm:
  method: linear
  weights: [1.0, 0.0]
seed: 1
n_jobs: 2
output: runs
