# The default course with the middle sonar dead for the approach to the boxes: the side sonars
# (at +-30 deg) have to see them.
name: fault-sonar-dropout
description: Default course with the middle sonar giving no echo for the first 8 s.
mode: target
duration_s: 45
seed: 1
target: {x_m: 4.0, y_m: 0.0}
world:
  obstacles:
    - {box: {center_m: [2.0, 0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
    - {box: {center_m: [2.0, -0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
faults:
  - {sonar_dropout: {sensor: middle, start_s: 0.0, duration_s: 8.0}}
expect:
  # a single fault may cost the target, never a collision
  outcome: [reached, stopped]
  max: {collisions: 0}
