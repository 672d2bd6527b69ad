# A straight road (560 m, 10 m/s cruise, smooth ground) with the miscalibrated truth of
# miscalibrated.yaml: what online calibration does without turns (README "Calibration").
name: straight_miscalibrated
description: "Straight road, constant 10 m/s cruise, miscalibrated truth"
t0_s: 1700000000
initial_rest_s: 1.5
final_rest_s: 1.5
route:
  start: [0, 0, 0, 0]
  a: [100, 0, 10.0, 0]
  b: [300, 0, 10.0, 0]
  c: [500, 0, 10.0, 0]
  finish: [560, 0, 0, 0]
terrain:
  hill_amplitude_m: 0.0
  roughness: 0.3
calibration_error:
  radar_rpy_deg: [0.0, 0.0, 2.0]
  radar_time_offset_s: 0.025
  lidar_time_offset_s: 0.040
