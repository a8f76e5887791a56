# Ref 2 helical (Table 3) at 2000 rpm / 200 bar, RT circuit, on moving gears (Sections 5.8,
# Figures 109 and 136): 50 um journal clearance, and the 25 um nominal tip clearance of
# Figure 109 (casing radius 19.32 mm over the 19.295 mm tip), a rigid casing.
#   gearopt simulate campaigns/simulations/ref2-helical-rt-micromotion.yaml --out runs/mm
# The same pump on centred gears: set micromotion: false.
name: ref2-helical-rt-micromotion
description: "Ref 2 helical, RT, 2000 rpm / 200 bar, micro-motion, 25 um tip clearance"
design: ref2-helical
operating_point: {speed_rpm: 2000, delta_p_bar: 200, inlet_bar: 1.0}
circuit: RT
fluid: iso-vg46-table11
grooves: section4.4
geometry:
  center_distance_mm: 31.79
  casing_radius_mm: 19.32
leakage:
  lateral_gap_um: 20
mechanics:
  micromotion: true
  journal: {clearance_um: 50}
