# A U-shaped trap opening towards the robot, the target behind it: the classic local minimum of a
# potential field. The robot has to notice it is stuck and follow the boundary out and round.
name: u-trap
description: U-shaped trap (1 m deep, 1.6 m wide) opening towards the robot, target behind it.
mode: target
duration_s: 180
seed: 1
observer: dead_reckoning
target: {x_m: 3.8, y_m: 0.0}
world:
  obstacles:
    - {wall: {from_m: [2.2, -0.8], to_m: [2.2, 0.8]}}
    - {wall: {from_m: [1.2, 0.8], to_m: [2.2, 0.8]}}
    - {wall: {from_m: [1.2, -0.8], to_m: [2.2, -0.8]}}
expect:
  outcome: reached
  min: {escapes: 1}
  max: {collisions: 0, final_distance_m: 0.6}
