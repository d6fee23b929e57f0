# A 90 deg corner to the left: the IR bar runs off the tape and the follower has to turn onto the
# new leg (the seed's situations 4a).
name: line-corner-90
description: Straight 2 m, a 90 deg corner to the left, then 2 m.
mode: line
duration_s: 40
seed: 1
world:
  line: {width_m: 0.05, paths_m: [[[-0.3, 0], [2.0, 0], [2.0, 2.0]]]}
expect:
  # the cross-track error is measured at the IR bar, which swings off the tape in the pivot
  outcome: completed
  min: {line_progress: 0.95}
  # 4.3 m of tape at the follower's 0.35 m/s with one pivot: well under 25 s
  max: {collisions: 0, line_cross_track_max_m: 0.25, time_s: 25}
