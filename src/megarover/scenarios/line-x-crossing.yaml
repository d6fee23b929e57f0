# A crossing line square across the track: drive straight over it and on to the end.
name: line-x-crossing
description: Straight 4 m track crossed square by another line at 2 m; go straight over.
mode: line
duration_s: 40
seed: 1
world:
  line:
    width_m: 0.05
    paths_m:
      - [[-0.3, 0], [4.0, 0]]
      - [[2.0, -1.0], [2.0, 1.0]]
expect:
  outcome: completed
  min: {line_progress: 0.95}
  max: {collisions: 0, line_cross_track_max_m: 0.05}
