# A gentle left curve (radius 1.5 m, 90 deg) between two straights.
name: line-curve
description: Gentle left curve of radius 1.5 m between two straights.
mode: line
duration_s: 40
seed: 1
world:
  line:
    width_m: 0.05
    paths_m:
      - [[-0.3, 0], [1, 0], [1.196, 0.013], [1.388, 0.051], [1.574, 0.114], [1.75, 0.201], [1.913, 0.31],
         [2.061, 0.439], [2.19, 0.587], [2.299, 0.75], [2.386, 0.926], [2.449, 1.112], [2.487, 1.304],
         [2.5, 1.5], [2.5, 3.5]]
expect:
  outcome: completed
  min: {line_progress: 0.95}
  max: {collisions: 0, line_cross_track_max_m: 0.05}
