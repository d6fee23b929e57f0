# The default course with the gyro frozen (the seed's I2C lock-up) for 4 s during the avoidance.
name: fault-gyro-freeze
description: Default course with the gyro frozen from 2 s to 6 s.
mode: target
duration_s: 45
seed: 1
target: {x_m: 4.0, y_m: 0.0}
world:
  obstacles:
    - {box: {center_m: [2.0, 0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
    - {box: {center_m: [2.0, -0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
faults:
  - {gyro_freeze: {start_s: 2.0, duration_s: 4.0}}
expect:
  # a single fault may cost the target, never a collision
  outcome: [reached, stopped]
  max: {collisions: 0}
