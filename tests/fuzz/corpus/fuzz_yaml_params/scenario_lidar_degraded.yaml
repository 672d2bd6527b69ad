# The default drive with a degraded LiDAR odometry: on the fast lower path (a featureless open
# stretch, few structures for scan matching) the odometry under-reports its motion for 20 s while
# still publishing at full rate and with nominal-looking poses; the lost distance never comes back.
name: lidar_degraded
description: "Default drive; LiDAR odometry under-reports motion by 70 % for 20 s on the lower path"
t0_s: 1700007200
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
  degradations:
    featureless: {kind: under_report, t_start_s: 55.0, t_end_s: 75.0, scale: 0.3}

radar_scene:
  tree_density_per_m2: 0.0015
  bush_density_per_m2: 0.008
