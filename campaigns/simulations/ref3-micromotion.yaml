# Ref 3 (Table 4), the CCHGP, at 2000 rpm / 200 bar (VT, Table 11 condition C2 as ref3.yaml)
# on moving gears (Sections 5.8, 6.3.2): the four journals move with the loads of the split
# tooth spaces, 50 um journal clearance, the 6 um nominal tip clearance of Table 4's casing
# (18.78 mm over the 18.774 mm tip) on a rigid casing. The chamber geometry stays at the
# nominal centre distance (center_distances: 1, a CCHGP's only choice).
#   gearopt simulate campaigns/simulations/ref3-micromotion.yaml --out runs/ref3-mm
name: ref3-micromotion
description: "Ref 3 CCHGP, VT, 2000 rpm / 200 bar, micro-motion on 50 um journals"
design: ref3
operating_point: {speed_rpm: 2000, delta_p_bar: 200, inlet_bar: 1.0}
circuit: VT
fluid: iso-vg46-table11
grooves: none
geometry:
  casing_radius_mm: 18.78
  opening_angle_deg: 70
leakage:
  lateral_gap_um: 20
mechanics:
  micromotion: true
  journal: {clearance_um: 50}
solver:
  max_revolutions: 4
