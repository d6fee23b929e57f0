# The seed report's final test (section III.C, photo 9): the rover starts on a cross, its target is
# four metres further on; two cardboard boxes stand between. Indoor, dead reckoning.
name: default
description: >-
  The report's final test: target 4 m ahead, two cardboard boxes between, indoor dead reckoning.
mode: target
duration_s: 40
seed: 1
robot: {pose: {x_m: 0, y_m: 0, yaw_deg: 0}}
observer: dead_reckoning
guidance: default
target: {x_m: 4.0, y_m: 0.0}
world:
  obstacles:
    - {box: {center_m: [2.0, 0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
    - {box: {center_m: [2.0, -0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
expect:
  outcome: reached
  min: {min_clearance_m: 0.05}
  max: {collisions: 0, final_distance_m: 0.6}
