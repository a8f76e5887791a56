# Figure 205 of Section 8.2: cosine-rack gear pair with z = 10, beta = A/m = 1.2. The text gives no
# module (Figure 206 only says "same module"), so module_mm is 1.0. Note: 4 beta^3 = 6.912 > N/2 + beta
# = 6.2, so this design lies beyond the Eq 49 singularity bound (beta_max(10) = 1.15445): the generated
# tooth has a swallowtail at its tip that the rack cuts away (tip radius 6.19604 m instead of 6.2 m).
name: cosine-z10
source: "Figure 205"
family: cosine
teeth: 10
beta: 1.2
module_mm: 1.0
