# A slow, twisty, rough trail with standstills: tight bends at 3–6 m/s, three stops (waiting at
# a gate, a blind crest, a washout), bumpy ground. Exercises standstill detection, low-speed
# radar Doppler (near the zero-Doppler leakage) and strong yaw rates.
name: twisty
description: "Slow twisty trail with three standstills on rough ground"
t0_s: 1700003600
initial_rest_s: 2.0
final_rest_s: 2.0

route:                       # name: [x_m (east), y_m (north), speed_mps, stop_s]
  start: [0, 0, 0, 0]
  bend_1: [18, 4, 4.5, 0]
  bend_2: [30, 20, 4.0, 0]
  bend_3: [22, 36, 4.5, 0]
  gate: [34, 50, 0, 4.0]
  bend_4: [52, 48, 5.0, 0]
  bend_5: [64, 34, 4.0, 0]
  bend_6: [80, 40, 5.5, 0]
  crest: [96, 58, 0, 3.0]
  bend_7: [110, 70, 4.5, 0]
  bend_8: [104, 88, 3.5, 0]
  bend_9: [86, 94, 4.5, 0]
  bend_10: [72, 110, 5.5, 0]
  washout: [84, 124, 0, 5.0]
  bend_11: [102, 128, 5.0, 0]
  bend_12: [116, 116, 4.0, 0]
  bend_13: [132, 122, 5.0, 0]
  bend_14: [146, 138, 4.5, 0]
  finish: [150, 152, 0, 0]

terrain:
  hill_amplitude_m: 0.8
  hill_wavelength_min_m: 50.0
  roughness: 1.0

dynamics:
  max_lat_accel_mps2: 3.5

radar_scene:
  tree_density_per_m2: 0.004
  bush_density_per_m2: 0.012
