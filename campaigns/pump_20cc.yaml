# From requirements to a pump (problem: pump): a 20 cm^3/rev external gear pump for three duty
# points in a VT circuit, asymmetric involute teeth, z = 10..16. The kinematic campaign
# (stage 1) feeds the simulator, which re-ranks each tooth count's front at the duty points
# (stage 3) and searches the geometry on the simulated objectives (stage 4); the MCDM picks
# get their relief grooves by simulation, their loads on moving journals and an operating map
# (stage 5). Every design gets the Section 4.4 grooves with the 1 deg porting overlap of
# Section 4.4.1 (the practical layout of a built pump) until its own are found.
#   gearopt run campaigns/pump_20cc.yaml
name: pump_20cc
problem: pump
description: "20 cm^3/rev, 1500 rpm / 200 bar, 2500 rpm / 100 bar, 800 rpm / 250 bar, VT"
requirements:
  displacement_cc: 20
  duty_points:
    - {speed_rpm: 1500, delta_p_bar: 200, weight: 0.5}
    - {speed_rpm: 2500, delta_p_bar: 100, weight: 0.25}
    - {speed_rpm: 800, delta_p_bar: 250, weight: 0.25}
  circuit: VT
  fluid: iso-vg46-table11
  limits:
    min_volumetric_efficiency: 0.75     # at every duty point
    max_chamber_pressure_bar: 500       # peak in a tooth space
    min_chamber_pressure_bar: 0.15      # bar abs, in a tooth space
    max_bearing_load_N: 15000           # peak on any journal bearing
    max_outer_diameter_mm: 60           # the gears' tip circle
    face_width_mm: [10, 40]
    min_tip_land_mm: 0.1
    module_mm: [2.0, 4.0]
search:
  family: involute-asymmetric
  teeth: {from: 10, to: 16}
  kinematic: {sobol_designs: 16384, pop_size: 40, generations: 60, islands: 2}
  rerank: {per_teeth: 5}
  simulated: {pop_size: 16, generations: 8}
  steps: 440
  picks: 2
  grooves: {initial: 6, pop_size: 6, generations: 2}
  map: {speeds_rpm: [800, 1500, 2500], pressures_bar: [100, 200, 250]}
mcdm: {method: linear, weights: [0.4, 0.3, 0.15, 0.15]}
seed: 1
n_jobs: 2
output: runs
