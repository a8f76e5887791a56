# Ref 3 (Table 4), the CCHGP, at 2000 rpm / 200 bar (VT, Table 11 condition C2 as ref3.yaml)
# with the four lateral films by the Reynolds equation, "axial static" (Section 6.3.2,
# Figures 154-155): the gears held at equal 20 um gaps, the thrust the axial balance must
# supply reported. The upper DCs (high pressure) meet the top faces and the lower DCs the
# bottom ones, so both gears' films push them down; the driver's total exceeds the driven
# gear's by about Eq 262.
#   gearopt simulate campaigns/simulations/ref3-films.yaml --out runs/ref3-films
name: ref3-films
description: "Ref 3 CCHGP, VT, 2000 rpm / 200 bar, lateral films, axial static (Figure 155)"
design: ref3
operating_point: {speed_rpm: 2000, delta_p_bar: 200, inlet_bar: 1.0}
circuit: VT
fluid: iso-vg46-table11
grooves: none
geometry:
  casing_radius_mm: 18.78
  opening_angle_deg: 70
lateral:
  model: reynolds
  mesh: medium
  gap_um: 20
  axial: static
  steps: 90
solver:
  max_revolutions: 4
  # the film metrics are not converged to 0.5 % at the default rtol 1e-4: from 1e-4 to 1e-5
  # the pressure ripple moves 0.9 % and the flow-ripple RMS 0.5 % (numpy model); at 1e-5 the
  # numpy model and the compiled kernels agree to 0.2 % in every metric, for 30 % more time
  rtol: 1.0e-5
