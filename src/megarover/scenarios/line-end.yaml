# End of line: a short tape ending in the open. The robot must stop near the end, not wander off.
name: line-end
description: Short 1.5 m tape ending in the open; the robot must stop at its end.
mode: line
duration_s: 20
seed: 1
world:
  line: {width_m: 0.05, paths_m: [[[-0.3, 0], [1.5, 0]]]}
expect:
  outcome: completed
  min: {line_progress: 0.9, final_x_m: 1.1}
  max: {collisions: 0, final_x_m: 1.9, path_length_m: 2.5}
