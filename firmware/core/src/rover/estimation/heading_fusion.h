// SPDX-License-Identifier: MIT
#pragma once
// Gyro + compass heading fusion (seed II.B.3.a; MODEL.md section 1 for the conventions).
// Inputs are already SI and ENU: gyro yaw rate CCW+ [rad/s], compass yaw CCW from East [rad].
//
// kSeed (the report's rule): predict yaw with the gyro (rates below a threshold count as zero);
//   if the compass is within a gate of the prediction the new heading IS the compass, otherwise
//   the prediction. No bias estimate; a wrong heading outside the gate is never corrected.
// kDefault: gated complementary filter with gyro-bias estimation, a discrete second-order loop
//     yaw  += (rate - bias) dt + Kp dt e,    bias -= Ki dt e,    e = wrap(compass - yaw_pred),
//   applied only when |e| < gate (a disturbed compass is ignored, the gyro carries on). Kp, Ki are
//   per second so the behaviour does not depend on the sample rate; Ki = Kp^2/4 is critically damped.
//   Recovery: if valid readings are rejected for reopen_after_s and their innovation stayed within
//   reopen_spread_rad (a consistent offset: wrong initial heading, gyro drift during a long outage,
//   not a disturbance that changes as the robot moves), the heading snaps to the compass.
// Both start from the first valid compass reading unless init_from_compass is false.
#include <stdint.h>

#include "rover/math/angle.h"

namespace rover {
namespace estimation {

/// Counters of what the fusion did with the compass.
struct HeadingFusionStatus {
  uint32_t compass_accepted{0};  ///< readings inside the gate (used)
  uint32_t compass_rejected{0};  ///< valid readings outside the gate (ignored)
  uint32_t compass_invalid{0};   ///< readings flagged invalid or not finite
  uint32_t reopened{0};          ///< times the heading snapped to the compass after a long rejection
  bool last_accepted{false};     ///< the most recent step used the compass
};

/// Algorithm variant of HeadingFusion: the seed's (baseline) or the project default.
enum class HeadingFusionVariant : uint8_t { kSeed = 0, kDefault = 1 };

struct HeadingFusionParams {
  /// Algorithm: kDefault (gated complementary + bias) or kSeed (the report's rule).
  HeadingFusionVariant variant{HeadingFusionVariant::kDefault};
  /// |rate| below this is treated as zero [rad/s]; the seed's anti-drift threshold. The default
  /// variant leaves it at 0 because the bias estimate does that job without losing slow turns.
  float gyro_deadband_rad_s{0.0f};
  /// Compass accepted when |wrap(compass - predicted)| < gate [rad].
  float gate_rad{math::deg_to_rad(15.0f)};
  /// Heading correction gain Kp [1/s] (kDefault); time constant ~ 2/Kp for Ki = Kp^2/4.
  float yaw_gain_per_s{0.3f};
  /// Bias correction gain Ki [1/s^2] (kDefault); 0 disables the bias estimate.
  float bias_gain_per_s2{0.0225f};
  /// Bias estimate clamp [rad/s] (MPU6050 zero-rate offsets are within about +-0.1 rad/s).
  float max_bias_rad_s{0.1f};
  /// Initial gyro bias [rad/s] (e.g. from calibration), also the value after reset().
  float initial_bias_rad_s{0.0f};
  /// After this long of continuous rejection the gate may re-open [s]; 0 = never.
  float reopen_after_s{5.0f};
  /// Maximum spread of the rejected innovations for the re-open to be taken [rad].
  float reopen_spread_rad{math::deg_to_rad(10.0f)};
  /// Take the first valid compass reading as the heading, without gating.
  bool init_from_compass{true};
};

class HeadingFusion {
 public:
  using Variant = HeadingFusionVariant;
  using Params = HeadingFusionParams;

  /// Values the robot should use (kDefault).
  static Params default_params() { return Params(); }
  /// The seed's rule: gyro threshold 1 deg/s, compass replaces the heading, no bias, no re-open.
  /// The report gives no numbers for the threshold or the gate; these are the project's reading.
  static Params seed_params();

  explicit HeadingFusion(const Params& params = Params());

  /// One step: gyro yaw rate [rad/s, CCW+], compass yaw [rad, ENU], whether the compass reading is
  /// valid (undisturbed by the sensing checks), time since the previous step [s]. Returns yaw [rad].
  float step(float gyro_rate_rad_s, float compass_yaw_rad, bool compass_valid, float dt_s);

  /// Set the heading [rad] and mark the fusion initialised (bias reset to initial_bias_rad_s).
  void reset(float yaw_rad);
  /// Forget everything: wait again for the first valid compass reading (if init_from_compass).
  void clear();
  /// Replace the bias estimate [rad/s], clamped to +-max_bias_rad_s (non-finite: ignored); e.g. 0
  /// once an at-rest calibration has been subtracted from the gyro upstream.
  void set_bias_rad_s(float bias_rad_s);

  /// Fused heading, CCW from East, in (-pi, pi] [rad].
  float yaw_rad() const { return _yaw_rad; }
  /// Estimated gyro bias (gyro reading minus true rate) [rad/s].
  float bias_rad_s() const { return _bias_rad_s; }
  /// Bias-corrected (and dead-banded) yaw rate of the last step [rad/s].
  float rate_rad_s() const { return _rate_rad_s; }
  /// False until the first valid compass reading (when init_from_compass) or reset().
  bool initialised() const { return _initialised; }
  const HeadingFusionStatus& status() const { return _status; }
  const Params& params() const { return _params; }

 private:
  void accept(float innovation_rad, float dt_s);
  void reject(float innovation_rad, float dt_s);
  void clear_run();

  Params _params;
  float _yaw_rad{0.0f};
  float _bias_rad_s{0.0f};
  float _rate_rad_s{0.0f};
  bool _initialised{false};
  // Current run of rejected readings: its duration and innovation extent relative to its first one.
  float _since_compass_s{0.0f};  // time since the previous usable compass reading
  float _run_s{0.0f};
  float _run_ref_rad{0.0f};
  float _run_min_rad{0.0f};
  float _run_max_rad{0.0f};
  bool _in_run{false};
  HeadingFusionStatus _status;
};

}  // namespace estimation
}  // namespace rover
