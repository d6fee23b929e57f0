# Outdoors with the EKF, 6 m to a target given by its GPS position; the fixes jump 8 m East and
# 3 m South for 5 s (multipath). The observer's gate must not follow the jump.
name: fault-gps-jump
description: Outdoor EKF run to a GPS target 6 m East; fixes offset by (8, -3) m from 4 s to 9 s.
mode: target
duration_s: 60
seed: 3
observer: ekf
gps: {origin: {lat_deg: 50.377799, lon_deg: -4.126823}}
target: {lat_deg: 50.377799, lon_deg: -4.1267384}
faults:
  - {gps_jump: {start_s: 4.0, duration_s: 5.0, offset_m: [8.0, -3.0]}}
expect:
  # a single fault may cost the target, never a collision
  outcome: [reached, stopped]
  max: {collisions: 0}
