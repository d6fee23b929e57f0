# The report's outdoor test (section III.B.2): the rover stands still on a wasteland for 12 min
# 20 s at the GPS origin (50.377799 N, 4.126823 W) while the locator estimates its position from
# the cheap receiver's non-Gaussian fixes. Run with the same seed as gps-stationary-kalman
# (the same GPS bytes) to compare the two observers. The seed's latching reach (guidance: seed)
# keeps the robot still: its target is where it stands.
name: gps-stationary-locator
description: >-
  Outdoor stationary GPS test of the report (12 min 20 s), observer: locator.
mode: target
duration_s: 740
seed: 7
friction: table   # the robot never moves: the precomputed friction table is exact enough and 30x faster
observer: locator
guidance: seed
gps: {origin: {lat_deg: 50.377799, lon_deg: -4.126823}}
target: {x_m: 0.0, y_m: 0.0}
sim: {stop_after_reached_s: null}
expect:
  outcome: reached
  max: {collisions: 0, path_length_m: 0.05, localisation_error_final_m: 3.0}
