# Outdoors with the GPS locator, 6 m to a target given by its GPS position; the receiver loses
# its fix for 20 s on the way, so the observer runs on odometry alone.
name: fault-gps-outage
description: Outdoor GPS locator run to a GPS target 6 m East; no fix from 5 s to 25 s.
mode: target
duration_s: 60
seed: 3
observer: locator
gps: {origin: {lat_deg: 50.377799, lon_deg: -4.126823}}
target: {lat_deg: 50.377799, lon_deg: -4.1267384}
faults:
  - {gps_outage: {start_s: 5.0, duration_s: 20.0}}
expect:
  # a single fault may cost the target, never a collision
  outcome: [reached, stopped]
  max: {collisions: 0}
