# The report's annex "Observer", dead-reckoning test: a straight line at the initial heading for
# 2 s at the desired 70 cm/s (the seed's potential field far from the target: K_t = 0.72 m/s).
name: dr-straight-2s
description: >-
  Dead-reckoning test of the report's annex: 2 s straight at 70 cm/s (seed guidance, target far ahead).
mode: target
duration_s: 2
seed: 1
observer: dead_reckoning
guidance: seed
target: {x_m: 30.0, y_m: 0.0}
expect:
  # travel like the seed's rover (1.18 m measured), estimate within the seed's error + 5 cm
  outcome: timeout
  min: {final_x_m: 0.9}
  max: {final_x_m: 1.8, collisions: 0, localisation_error_final_m: 0.07}
