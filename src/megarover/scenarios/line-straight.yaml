# Straight black tape, 4 m, ending in the open: follow it and stop at its end.
name: line-straight
description: Straight 5 cm tape, 4 m long; follow it to its end.
mode: line
duration_s: 30
seed: 1
world:
  line: {width_m: 0.05, paths_m: [[[-0.3, 0], [4.0, 0]]]}
expect:
  outcome: completed
  min: {line_progress: 0.95}
  max: {collisions: 0, line_cross_track_max_m: 0.05}
