# Relief grooves for Ref 2 spur (Table 3, dual flank at 31.79 mm), placed by the Section 4.4
# rule (Eqs 141-148, Figure 87a): maximum delivery, eta1 = eta2 = 0.
name: ref2-spur-section4.4
source: "Table 3 (Ref 2 spur) with the Section 4.4 placement (Eqs 141-148, Figure 87a)"
design: ref2-spur
kind: section4.4
contact: dual
eta1: 0.0
eta2: 0.0
align: contacts
# Output of gearmodel.grooves.section44_layout(load_design("ref2-spur")) at 31.79 mm, for
# reference only (not read back; tests/test_grooves.py checks the constructor reproduces it).
recorded:
  center_distance_mm: 31.79
  contact_ratio_primary: 1.1493
  contact_ratio_secondary: 1.1493
  working_pressure_angle_deg: [22.0, 22.0]
  delivery_edge_mm: [1.9513, 1.9513]
  suction_edge_mm: [1.9513, 1.9513]
  delivery_x_mm: [12.465, 19.325]
  suction_x_mm: [12.465, 19.325]
  outer_mm: 10.9383
