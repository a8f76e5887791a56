# Relief grooves for Gear 1 of Section 8.3 (Table 18, dual flank at 35 mm), placed by the
# Section 4.4 rule (Eqs 141-148, Figure 87a): maximum delivery, eta1 = eta2 = 0, every tooth
# space switches from the delivery to the suction groove at its minimum volume (Eq 141).
# Rectangular grooves, inner edges parallel to the line of centres; mirror-symmetric about
# it (Section 8.3: "dual-flank gear pump should use symmetric groove design").
# Figure 213 (the optimised bushing) is not in the text; this is the kinematic placement.
name: gear1-section8.3
source: "Section 8.3 (Table 18, Figure 213a) with the Section 4.4 placement (Eqs 141-148, Figure 87a)"
design: gear1
kind: section4.4
contact: dual
eta1: 0.0
eta2: 0.0
align: contacts
# Output of gearmodel.grooves.section44_layout(load_design("gear1")) at 35 mm, for reference
# only (not read back; tests/test_grooves.py checks that the constructor reproduces it).
recorded:
  center_distance_mm: 35.0
  contact_ratio_primary: 1.3277
  contact_ratio_secondary: 1.3277
  working_pressure_angle_deg: [20.0, 20.0]
  delivery_edge_mm: [1.7338, 1.7338]      # gear-1 side (x < a/2), gear-2 side: d* cos(alpha')
  suction_edge_mm: [1.7338, 1.7338]
  delivery_x_mm: [14.35, 20.65]           # between the root circles, from gear 1's centre
  suction_x_mm: [14.35, 20.65]
  outer_mm: 10.6771                       # height of the addendum-circle intersection
