// SPDX-License-Identifier: MIT
#pragma once
// What a SITL run produces (SITL.md "SITL run"): arrays sampled at SimConfig::record_period_s,
// events, the sensor board's log rows, counters and the outcome. Plain data, bound to Python as a
// dict of numpy arrays.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/link/link_channel.h"

namespace rover {
namespace sim {

/// One event of the run.
struct SimEvent {
  double t_s{0.0};
  /// "failsafe_entered", "failsafe_left", "escape_started", "line_lost", "line_end",
  /// "target_reached" (motor board), "truth_reached" (CG within target_tolerance_m),
  /// "collision", "link_blackout_start"/"_end", "link_corruption_start"/"_end",
  /// "gyro_freeze_start"/"_end", "gps_outage_start"/"_end", "gps_jump_start"/"_end",
  /// "sonar_dropout_start"/"_end", "corrupted_accepted" (a damaged frame passed the board's checks).
  std::string kind;
  std::string detail;
};

/// Counts of the run.
struct SimCounters {
  /// Collision episodes (footprint entering an obstacle).
  std::uint32_t collisions{0};
  /// Times the motor board entered its failsafe (the initial one before the first frame excluded).
  std::uint32_t failsafe_events{0};
  std::uint32_t escapes{0};
  std::uint32_t line_lost_events{0};
  /// Both directions of the link: frames handed to the transport, dropped (random loss,
  /// blackout, overflow), delivered with corrupted bytes.
  std::uint64_t frames_sent{0};
  std::uint64_t frames_lost{0};
  std::uint64_t frames_corrupted{0};
  /// The motor board's LinkMonitor: frames rejected, by reason, and accepted.
  std::uint64_t frames_rejected{0};
  std::uint64_t rejected_bad_length{0};
  std::uint64_t rejected_bad_crc{0};
  std::uint64_t rejected_bad_version{0};
  std::uint64_t rejected_bad_type{0};
  std::uint64_t rejected_bad_value{0};
  std::uint64_t frames_accepted{0};
  /// Status frames the sensor board rejected.
  std::uint64_t status_rejected{0};
  /// Corrupted frames a board accepted anyway (its checks could not tell): the frames the robot
  /// did act on although they were damaged. The CRC-16 passes ~7e-6 of the simulator's
  /// multi-byte corruptions (CRC-8 passed ~2e-3); see docs/protocol.md.
  std::uint64_t corrupted_accepted{0};
  /// Control steps the motor board ran; sensor board log rows.
  std::uint64_t control_steps{0};
  std::uint64_t log_rows{0};
};

struct SimResult {
  // ---- arrays, one sample per record period (truth first) ----
  std::vector<double> t_s;
  /// Truth pose, world ENU; yaw wrapped to (-pi, pi] [m], [rad].
  std::vector<double> x_m, y_m, yaw_rad;
  /// Truth tread speeds r * omega [m/s].
  std::vector<double> v_left_m_s, v_right_m_s;
  /// Motor board pose estimate, mapped into the world frame (+ est_offset_*) [m], [rad].
  std::vector<double> est_x_m, est_y_m, est_yaw_rad;
  /// Motor board commands: PWM 0..255 and direction (link::MotorDirection: 0 release,
  /// 1 forward, 2 backward, 3 brake).
  std::vector<std::uint8_t> pwm_left, pwm_right, dir_left, dir_right;
  /// Motor board failsafe active (0/1).
  std::vector<std::uint8_t> failsafe;
  /// IR line state the sensor board sees, L<<2 | M<<1 | R (1 = line).
  std::vector<std::uint8_t> line_bits;
  /// Guidance state code (FieldMode or LineState, see guidance_state_name).
  std::vector<std::uint8_t> guidance_state;
  /// Footprint clearance to the nearest obstacle (+inf without obstacles) [m].
  std::vector<double> clearance_m;
  /// Distance to the nearest tape centreline (+inf without tape) and progress 0..1 along the first.
  std::vector<double> tape_distance_m, tape_progress;
  /// Truth distance from the CG to the target [m] (target mode; NaN in line mode).
  std::vector<double> target_distance_m;
  /// Sensor board: gyro rate (bias corrected) and fused heading [rad/s], [rad].
  std::vector<double> gyro_rate_rad_s, fused_yaw_rad;
  /// Sensor board's last sonar ranges (NaN unless the reading is ok) [m].
  std::vector<double> sonar_left_m, sonar_middle_m, sonar_right_m;

  std::vector<SimEvent> events;
  /// The SD log: the header line first, then every row the sensor board produced ("\n" ended).
  std::vector<std::string> log_lines;

  SimCounters counters;
  /// Per direction: sensor board -> motor board, and back.
  LinkStats link_to_motor;
  LinkStats link_to_sensor;

  // ---- outcome ----
  bool reached{false};
  double reached_time_s{-1.0};
  bool collided{false};
  double collision_time_s{-1.0};
  /// Line mode: the follower ended in kEnd ("end") or kLost ("lost"); empty otherwise.
  std::string line_result;
  double end_time_s{0.0};
  /// Why the run ended: "duration", "collision", "reached", "line_end", "line_lost".
  std::string end_reason;
  /// World target [m] (NaN in line mode) and the offset added to the board pose to get est_* [m].
  double target_x_m{0.0}, target_y_m{0.0};
  double est_offset_x_m{0.0}, est_offset_y_m{0.0};
  /// Wall-clock time of the run [s]; sim time / wall time.
  double wall_time_s{0.0};
  double real_time_factor{0.0};
  /// CPU time of the thread that ran it [s] (equals wall time on an idle core; the fair measure
  /// on a machine shared with other jobs).
  double cpu_time_s{0.0};
};

}  // namespace sim
}  // namespace rover
