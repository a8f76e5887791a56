# Ref 3 (Table 4), the continuous-contact helical pump (CCHGP), at 2000 rpm / 200 bar with
# constant pressures at both ports (VT, Figure 106): the upper/lower DC pressures of Figure
# 147 and the delivery flow of Figure 148. Table 11 condition C2: 20 um lateral gap, the
# Table 11 fluid. Pitch centre distance 32.00 mm (m_t N); casing radius 18.78 mm and the
# port opening at 70 deg (casing_opening_start_deg) of Table 4. No relief grooves.
name: ref3
description: "Ref 3 CCHGP, VT, 2000 rpm / 200 bar, Table 11 condition C2 (Figures 147, 148)"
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
# The cycle-to-cycle change of the Ref 3 chamber pressures levels off at 0.6-4 % of their
# swing (the sealed parts' 800 bar peaks and the lower DCs' 0.03-60 bar dips), above the
# periodicity test's 0.2 %, while the summary metrics settle by the third revolution (eta_v
# 0.97542 after 3 revolutions, 0.97570 after 40): the run stops after 10 and says it is not
# periodic (summary `periodic: false`) instead of running 40.
solver:
  max_revolutions: 10
