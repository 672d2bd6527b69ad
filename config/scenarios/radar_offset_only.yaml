# The default drive (config/scenarios/default.yaml, same route, terrain and sensors) with only
# the radar's time offset in the truth: its beams are stamped 25 ms late; mounting and LiDAR as
# vehicle.yaml. Separates the radar offset's effect from the yaw's and the LiDAR offset's
# (README "Calibration").
name: radar_offset_only
description: "Default drive; truth radar stamps 25 ms late (mounting and LiDAR nominal)"
t0_s: 1700000000
initial_rest_s: 1.5
final_rest_s: 1.5

route:                       # name: [x_m (east), y_m (north), speed_mps, stop_s]
  start: [0, 0, 0, 0]
  loop_1: [32, 0, 8.0, 0]
  loop_2: [72, 6, 9.5, 0]
  loop_3: [104, 28, 9.0, 0]
  loop_4: [108, 60, 8.5, 0]
  loop_5: [84, 84, 9.0, 0]
  loop_6: [44, 88, 9.5, 0]
  loop_7: [12, 72, 9.0, 0]
  loop_8: [-4, 44, 8.5, 0]
  loop_9: [4, 16, 8.0, 0]
  descent_1: [30, -10, 7.5, 0]
  descent_2: [45, -50, 8.0, 0]
  lower_1: [90, -72, 10.0, 0]
  lower_2: [160, -82, 12.5, 0]
  lower_3: [230, -88, 12.5, 0]
  edge: [262, -95, 8.0, 0]
  hairpin_1: [275, -110, 4.0, 0]
  hairpin_2: [262, -122, 5.0, 0]
  back_1: [210, -118, 11.0, 0]
  back_2: [130, -110, 12.5, 0]
  back_3: [70, -95, 10.0, 0]
  climb: [25, -35, 6.0, 0]
  approach: [8, -12, 4.0, 0]
  finish: [0, -4, 0, 0]

terrain:
  hill_amplitude_m: 1.2
  roughness: 1.0
  bump_amplitude_1m_m: 0.007
  steps:
    upper_to_lower: {x_m: 0, y_m: -40, dir_x: 0.1, dir_y: -1.0, drop_m: 7.0, width_m: 15.0}

lidar:
  outlier_rate_per_s: 0.01

radar_scene:
  tree_density_per_m2: 0.0015
  bush_density_per_m2: 0.008

calibration_error:           # truth minus vehicle.yaml (roamer/sim/calibration_error.h)
  radar_time_offset_s: 0.025       # a beam stamped t was taken at t − 0.025 s
