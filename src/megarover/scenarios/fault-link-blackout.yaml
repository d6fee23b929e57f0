# The default course with two link blackouts (cable unplugged): the motor board must brake within
# 100 ms of the last frame (failsafe) and drive on when frames come back.
name: fault-link-blackout
description: Default course with link blackouts at 3 s (1 s) and 9 s (0.5 s).
mode: target
duration_s: 45
seed: 1
target: {x_m: 4.0, y_m: 0.0}
world:
  obstacles:
    - {box: {center_m: [2.0, 0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
    - {box: {center_m: [2.0, -0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
faults:
  - {link_blackout: {start_s: 3.0, duration_s: 1.0}}
  - {link_blackout: {start_s: 9.0, duration_s: 0.5}}
expect:
  # brake within 100 ms of losing the link, drive on when it is back
  outcome: reached
  min: {failsafe_events: 2}
  max: {collisions: 0, max_failsafe_latency_s: 0.1}
