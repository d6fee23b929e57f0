# The report's annex "Observer", test 4: 4 s straight, then 2 s at pi/6 of the initial heading, at
# the desired 70 cm/s. The boards take a single target, so the heading change comes from the target
# bearing: the run starts facing East with the target 30 deg to the left, turns by pi/6 and drives
# straight on it (the same heading change through the dead reckoning, at the start instead of after
# 4 s) for the test's 6 s.
name: dr-straight-then-turn
description: >-
  Dead-reckoning test 4 of the report's annex (6 s at 70 cm/s with a pi/6 heading change; the change
  comes first because the boards take one target).
mode: target
duration_s: 6
seed: 1
observer: dead_reckoning
guidance: seed
target: {x_m: 25.98, y_m: 15.0}
expect:
  # estimate within the seed's error (17 cm in x, 4 cm in y) + 5 cm
  outcome: timeout
  max: {collisions: 0, localisation_error_final_m: 0.22}
