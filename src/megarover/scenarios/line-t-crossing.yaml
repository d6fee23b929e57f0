# A T: the line ends on a crossing line. The follower takes its default side (right); the first
# path is that route, the second the other arm of the T.
name: line-t-crossing
description: T junction reached straight on; the follower takes its default side (right).
mode: line
duration_s: 40
seed: 1
world:
  line:
    width_m: 0.05
    paths_m:
      - [[-0.3, 0], [2.0, 0], [2.0, -1.5]]
      - [[2.0, 0], [2.0, 1.5]]
expect:
  # progress along the first path (the right branch): it took the default side
  outcome: completed
  min: {line_progress: 0.95}
  max: {collisions: 0, line_cross_track_max_m: 0.25}
