# Ref 2 helical at 2000 rpm / 200 bar, RT circuit: the full coupled model (Sections 5.8-5.9,
# Figure 157): gears on their journals (50 um clearance) floating axially on the four Reynolds
# films, with a balancing piston on the driver at the delivery pressure (8.5 mm: 1135 N at
# 200 bar, about the driver's Eq 262 load; the driven gear's pressure and contact loads
# cancel, Eq 259). A film below min_film_um stops the run as a failed balance, with its time.
#   gearopt simulate campaigns/simulations/ref2-helical-rt-films-dynamic.yaml --out runs/float
name: ref2-helical-rt-films-dynamic
description: "Ref 2 helical, RT, 2000 rpm / 200 bar, micro-motion, floating gears, piston"
design: ref2-helical
operating_point: {speed_rpm: 2000, delta_p_bar: 200, inlet_bar: 1.0}
circuit: RT
fluid: iso-vg46-table11
grooves: section4.4
geometry:
  center_distance_mm: 31.79
  casing_radius_mm: 19.32
mechanics:
  micromotion: true
  journal: {clearance_um: 50}
lateral:
  model: reynolds
  mesh: medium
  gap_um: 20
  axial: dynamic
  pistons_mm: [8.5, 0]
  steps: 90
