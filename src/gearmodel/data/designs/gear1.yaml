# Gear 1 of Section 8.3, Table 18 (dual flank). "Root fillet coefficient 0.4" is rho = 0.4 mm (ERRATA E16).
name: gear1
source: "Table 18"
family: involute-symmetric
teeth: 14
module_mm: 2.5
profile_shift: 0.0
addendum_mm: 3.0
dedendum_mm: 3.15
pressure_angle_drive_deg: 20.0
pressure_angle_coast_deg: 20.0
fillet_radius_drive_mm: 0.4
fillet_radius_coast_mm: 0.4
width_mm: 35.0
center_distance_mm: 35.0
