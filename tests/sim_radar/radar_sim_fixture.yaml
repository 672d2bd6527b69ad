# Fixture for test_radar_sim_yaml: a partial file (the rest keeps the defaults).
effects:
  interference: false
  speckle: true
noise:
  floor_power: 2.5
  pixel_sigma_db: 0.5
clutter:
  gamma_db: -18.0
  critical_grazing_deg: 2.0
antenna:
  el_sidelobe_db: -30.0
objects:
  corridor_m: 60.0
  bush:
    density_per_m2: 0.02
    swerling: 3
movers:
  per_minute: 0.5
windows:
  range: taylor
  range_sll_db: -40.0
  sidelobe_extent_bins: 16
leakage:
  zero_doppler_ridge_db: 6.0
interference:
  probability: 0.1
