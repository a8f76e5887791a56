# Ref 3, Table 4: 8-tooth continuous-contact helical gear pump (CCHGP) with the
# involute/circular-arc profile of Section 2.2.1 (Eqs 35-41), see gearmodel.cchgp.
# Pitch radius R = m_t N / 2 = 16 mm = half the journal-bearing centre distance (dual flank).
# The untruncated tip R + r = 18.774 mm (Eq 35) reproduces the ideal displacement 18.875 cc/rev;
# the printed addendum radius 18.755 mm is the truncated tip (ERRATA E19). CR_helix = 1 at
# beta_p = 21.4399 deg, printed 21.44 deg (E19).
# The printed ideal displacement of Table 4 is 18.875 cc/rev; `gearopt evaluate ref3` computes it.
name: ref3
source: "Table 4"
family: cchgp
teeth: 8
transverse_module_mm: 4.0
transverse_pressure_angle_deg: 28.0
width_mm: 32.0
helix_angle_deg: 21.44
addendum_radius_mm: 18.755
casing_radius_mm: 18.780
casing_opening_start_deg: 70.0
casing_opening_end_deg: 290.0
journal_bearing_center_distance_mm: 32.00
journal_bearing_radial_clearance_mm: 0.05
axial_gap_each_side_mm: 0.02
