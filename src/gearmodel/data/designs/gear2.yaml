# Gear 2 of Section 8.3, Table 19 (single flank at 35 mm). The printed module 2.443 is
# 17.35/7.1 = 2.443662 mm rounded (ERRATA E16); 17.35/7.1 is written out to full precision.
name: gear2
source: "Table 19"
family: involute-symmetric
teeth: 14
module_mm: 2.443661971830986
profile_shift: 0.1
addendum_mm: 3.15
dedendum_mm: 3.15
pressure_angle_drive_deg: 20.0
pressure_angle_coast_deg: 20.0
fillet_radius_drive_mm: 0.4
fillet_radius_coast_mm: 0.4
width_mm: 35.0
center_distance_mm: 35.0
