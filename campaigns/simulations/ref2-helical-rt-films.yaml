# Ref 2 helical (Table 3) at 2000 rpm / 200 bar, RT circuit, with the four lateral films by the
# Reynolds equation (Sections 5.7.2, 6.3.2; Figures 153-155) in the "axial static" scenario:
# both gears held at 20 um from each bushing; the summary's lateral block gives the thrust the
# axial balance must supply (balance_thrust_driver_N / _driven_N) beside Eq 262.
#   gearopt simulate campaigns/simulations/ref2-helical-rt-films.yaml --out runs/films
# Floating gears on moving journals: ref2-helical-rt-films-dynamic.yaml.
name: ref2-helical-rt-films
description: "Ref 2 helical, RT, 2000 rpm / 200 bar, Reynolds lateral films, axial static"
design: ref2-helical
operating_point: {speed_rpm: 2000, delta_p_bar: 200, inlet_bar: 1.0}
circuit: RT
fluid: iso-vg46-table11
grooves: section4.4
geometry:
  center_distance_mm: 31.79
  casing_radius_mm: 19.32
lateral:
  model: reynolds
  mesh: medium
  gap_um: 20
  axial: static
  steps: 90
