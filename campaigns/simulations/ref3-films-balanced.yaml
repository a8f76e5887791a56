# Ref 3 (Table 4), the CCHGP, at 2000 rpm / 200 bar (VT, Table 11 condition C2): "axial
# dynamic" (Section 6.3.2, Figures 156-157) on centred journals, with the balancing pistons
# that ref3-films.yaml's axial static run asks for (summary.json: balance_piston_mm_driver
# 13.75, balance_piston_mm_driven 9.69), at the delivery pressure under each bottom shaft end.
# The 12 mm / 6 mm pistons of ref3-films-dynamic.yaml supply less than that thrust.
#   gearopt simulate campaigns/simulations/ref3-films-balanced.yaml --out runs/ref3-balanced
name: ref3-films-balanced
description: "Ref 3 CCHGP, VT, 2000 rpm / 200 bar, floating gears, 13.75 / 9.69 mm pistons"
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
  pistons_mm: [13.75, 9.69]
  steps: 90
solver:
  max_revolutions: 16
