# Break-in of Ref 2 helical (Section 5.8.4, the sponsor's 250 bar / 600 rpm): the gears move on
# their 50 um journals, the tooth tips cut the aluminium casing of 25 um nominal tip clearance
# (Figure 109: 19.32 mm over the 19.295 mm tip), and the run writes the worn bore, casing.npz:
#   gearopt simulate campaigns/simulations/ref2-helical-breakin.yaml --out runs/breakin
# Figure 145, the worn pump at 1500 rpm over 50-250 bar:
#   gearopt map campaigns/simulations/ref2-helical-rt-micromotion.yaml --speeds 1500 \
#     --pressures 50:250:5 --casing runs/breakin/casing.npz --out runs/fig145
name: ref2-helical-breakin
description: "Ref 2 helical, break-in at 600 rpm / 250 bar: casing wear recorded"
design: ref2-helical
operating_point: {speed_rpm: 600, delta_p_bar: 250, inlet_bar: 1.0}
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
  casing: {wear: record}
