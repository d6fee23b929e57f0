# The default course through a region of abnormal magnetic field (the seed's room): the compass
# turns by 40 deg over the first metre and a half.
name: fault-compass-disturbance
description: Default course with a 40 deg compass disturbance over the first 1.5 m.
mode: target
duration_s: 45
seed: 1
target: {x_m: 4.0, y_m: 0.0}
world:
  obstacles:
    - {box: {center_m: [2.0, 0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
    - {box: {center_m: [2.0, -0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
faults:
  - {compass_disturbance: {center_m: [0.8, 0.0], radius_m: 0.8, deflection_deg: 40}}
expect:
  # a single fault may cost the target, never a collision
  outcome: [reached, stopped]
  max: {collisions: 0}
