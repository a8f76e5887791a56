# Relief grooves for Gear 2 of Section 8.3 (Table 19, single flank at 35 mm, backlash
# 0.2709 mm), placed by the Section 4.4 single-flank rule (Eq 137, Figure 81a): maximum
# delivery, eta = 0, the combined space DC1 + DC2 switches at its minimum volume, where its
# two drive contacts are gamma_d/2 from the pitch point on the primary line of action.
# The edge distances are equal at eta = 0; the grooves are centred on the switching contacts
# (align: contacts), which lie at (a/2 - s, +e) and (a/2 + s, -e): the layout is point-
# symmetric about the pitch point and therefore asymmetric about the line of centres
# (Section 8.3: "single-flank gear pump should use asymmetric relief groove design").
# Figure 213b is not in the text; this is the kinematic placement.
name: gear2-section8.3
source: "Section 8.3 (Table 19, Figure 213b) with the Section 4.4 placement (Eq 137, Figure 81a)"
design: gear2
kind: section4.4
contact: single
eta1: 0.0
align: contacts
# Output of gearmodel.grooves.section44_layout(load_design("gear2")) at 35 mm, for reference
# only (not read back; tests/test_grooves.py checks that the constructor reproduces it).
recorded:
  center_distance_mm: 35.0
  contact_ratio_primary: 1.6090             # at the operating pitch radius a/2 (E16)
  working_pressure_angle_deg: 23.2898
  delivery_edge_mm: [3.3131, 3.3131]        # (gamma_d/2) cos(alpha'_w)
  suction_edge_mm: [3.3131, 3.3131]
  delivery_x_mm: [12.7739, 19.3739]         # centred 1.4261 mm towards gear 1
  suction_x_mm: [15.6261, 22.2261]          # centred 1.4261 mm towards gear 2
  outer_mm: 10.6771
