# A 2 m wall square across the way to the target: the potential field alone stalls in front of it;
# the escape (boundary following) must take the robot round one end.
name: wall-between
description: A 2 m wall between the robot and a target 3.5 m ahead.
mode: target
duration_s: 90
seed: 1
observer: dead_reckoning
target: {x_m: 3.5, y_m: 0.0}
world:
  obstacles:
    - {wall: {from_m: [1.6, -1.0], to_m: [1.6, 1.0]}}
expect:
  outcome: reached
  min: {escapes: 1}
  max: {collisions: 0, final_distance_m: 0.6}
