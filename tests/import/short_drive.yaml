# A 35 s cut of the default drive's opening (rest, accelerate, part of the rough loop, a bend):
# the bag round-trip test runs it six times, so it is kept short.
name: short_loop
description: "Opening of the default drive: rest, accelerate, rough loop section"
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
  loop_6: [60, 88, 6.0, 0]
  finish: [48, 88, 0, 0]

terrain:
  hill_amplitude_m: 1.2
  roughness: 1.0
  bump_amplitude_1m_m: 0.007

radar_scene:
  tree_density_per_m2: 0.0015
  bush_density_per_m2: 0.008
