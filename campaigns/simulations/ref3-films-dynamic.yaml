# Ref 3 (Table 4), the CCHGP, at 2000 rpm / 200 bar (VT, Table 11 condition C2 as ref3.yaml):
# "axial dynamic" (Section 6.3.2, Figures 156-157), each gear floating on its two Reynolds
# films with a balancing piston under its bottom shaft end at the delivery pressure
# (12 mm / 6 mm: 2262 N / 565 N at 200 bar). A film below min_film_um stops the run as a
# failed balance, with its time.
#   gearopt simulate campaigns/simulations/ref3-films-dynamic.yaml --out runs/ref3-float
name: ref3-films-dynamic
description: "Ref 3 CCHGP, VT, 2000 rpm / 200 bar, floating gears on the films, 12 / 6 mm pistons (Figure 157)"
design: ref3
operating_point: {speed_rpm: 2000, delta_p_bar: 200, inlet_bar: 1.0}
circuit: VT
fluid: iso-vg46-table11
grooves: none
geometry:
  casing_radius_mm: 18.78
  opening_angle_deg: 70
lateral:
  model: reynolds
  mesh: medium
  gap_um: 20
  axial: dynamic
  pistons_mm: [12, 6]
  steps: 90
solver:
  max_revolutions: 4
