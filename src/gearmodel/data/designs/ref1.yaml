# Ref 1, Table 2: single-flank asymmetric pump (Eq 68 has no solution, ERRATA E20).
# Table 2 labels the coast angle alpha_{0,d} (E20). Addendum and dedendum follow from the printed
# radii: h_a = R_a - m(z/2 + x) = 19.27 - 16.3296 mm, h_b = m(z/2 + x) - R_r = 16.3296 - 13.33 mm.
# The fillet radius is not printed; 0.3 mm gives the printed CR_p = 2.0 to its one decimal (1.994).
name: ref1
source: "Table 2"
family: involute-asymmetric
teeth: 18
module_mm: 2.016
profile_shift: -0.9
addendum_mm: 2.9404
dedendum_mm: 2.9996
pressure_angle_drive_deg: 30.0
pressure_angle_coast_deg: 15.0
fillet_radius_drive_mm: 0.3
fillet_radius_coast_mm: 0.3
width_mm: 39.0
center_distance_mm: 33.36
