# Ref 2 spur, Table 3: dual-flank symmetric pump at 31.79 mm.
name: ref2-spur
source: "Table 3"
family: involute-symmetric
teeth: 11
module_mm: 2.89
profile_shift: 0.0
addendum_mm: 3.4
dedendum_mm: 3.43
pressure_angle_drive_deg: 22.0
pressure_angle_coast_deg: 22.0
fillet_radius_drive_mm: 0.4
fillet_radius_coast_mm: 0.4
width_mm: 30.0
center_distance_mm: 31.79
