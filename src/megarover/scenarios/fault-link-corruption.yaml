# The default course on a noisy bus: 1 byte in 100 corrupted in both directions for the whole run.
# Every damaged frame must be rejected by the boards' decoders (CRC-16, length, version, values).
name: fault-link-corruption
description: Default course with 1 % of the link bytes corrupted, whole run.
mode: target
duration_s: 45
seed: 1
target: {x_m: 4.0, y_m: 0.0}
world:
  obstacles:
    - {box: {center_m: [2.0, 0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
    - {box: {center_m: [2.0, -0.17], size_m: [0.30, 0.34], yaw_deg: 0}}
faults:
  - {link_corruption: {byte_error_rate: 0.01}}
expect:
  # The CRC-16 passes ~1.4e-6 of frames damaged at this rate (docs/protocol.md): none may get through
  outcome: reached
  min: {rejected_frames: 20}
  max: {collisions: 0, corrupted_frames_accepted: 0}
