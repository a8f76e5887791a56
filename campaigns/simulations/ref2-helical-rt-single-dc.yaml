# Ref 2 helical (Table 3) at 2000 rpm / 200 bar, RT circuit, with perfect radial and lateral
# sealing and no backflow groove: the single-DC pressurization problem of Section 7.3.1
# (configuration C1 of Section 7.3.2), whose S1 + S2 superposition is Figure 196:
#   gearopt ripple campaigns/simulations/ref2-helical-rt-single-dc.yaml --validate --out runs/fig196
name: ref2-helical-rt-single-dc
description: "Ref 2 helical, RT, 2000 rpm / 200 bar, sealed spaces (Section 7.3.1, Figure 196)"
design: ref2-helical
operating_point: {speed_rpm: 2000, delta_p_bar: 200, inlet_bar: 1.0}
circuit: RT
fluid: iso-vg46-table11
grooves: section4.4
geometry:
  center_distance_mm: 31.79
  casing_radius_mm: 19.36
leakage:
  enabled: false
