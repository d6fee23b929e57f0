// SPDX-License-Identifier: MIT
#pragma once
// PID with derivative on measurement, output clamps and conditional-integration anti-windup
// (MODEL.md section 11). The seed's form (derivative of the error, no anti-windup) is kept as options.
#include <float.h>
#include <stdint.h>

namespace rover {
namespace control {

struct PidParams {
  /// Proportional gain [output / error unit].
  float kp{1.0f};
  /// Integral gain [output / (error unit * s)].
  float ki{0.0f};
  /// Derivative gain [output * s / error unit]; acts on -d(measurement)/dt unless derivative_on_error.
  float kd{0.0f};
  /// Output limits, applied to feed-forward + P + I + D [output units]; requires out_min <= out_max.
  float out_min{-FLT_MAX};
  float out_max{FLT_MAX};
  /// Limits of the integral term itself (already multiplied by ki) [output units].
  float integral_min{-FLT_MAX};
  float integral_max{FLT_MAX};
  /// First-order low-pass time constant on the derivative input; 0 disables the filter [s].
  float derivative_filter_s{0.0f};
  /// Freeze the integral while the output is saturated in the direction the integral would push it.
  bool anti_windup{true};
  /// Seed form: D acts on the error difference (kicks at set-point steps). Default false.
  bool derivative_on_error{false};
};

/// Discrete PID, rectangular integration, time step passed in.
class Pid {
 public:
  explicit Pid(const PidParams& params = PidParams()) { set_params(params); }

  /// Error = setpoint - measurement; derivative from successive measurements (first call: D = 0).
  float update(float setpoint, float measurement, float dt_s, float feedforward = 0.0f);
  /// As update(), with the measurement's derivative measured elsewhere (e.g. the gyro rate) [unit/s].
  float update_with_rate(float setpoint, float measurement, float measurement_rate, float dt_s,
                         float feedforward = 0.0f);
  /// Core step on a precomputed error (e.g. a wrapped heading error) and measurement rate [unit/s].
  /// dt_s <= 0 or a non-finite input leaves the state untouched and returns the last output.
  float update_error(float error, float measurement_rate, float dt_s, float feedforward = 0.0f);

  /// Clear the integral, derivative memory and last output.
  void reset();
  /// Set the integral term (output units), clamped to the integral limits: bumpless start.
  void set_integral(float integral);

  float integral() const { return _integral; }
  float last_output() const { return _output; }
  /// True when the last output was clamped.
  bool saturated() const { return _saturated; }
  const PidParams& params() const { return _params; }
  void set_params(const PidParams& params) {
    _params = params;
    _filtered = params.derivative_filter_s > 0.0f;
    _rate_used = !params.derivative_on_error && (params.kd != 0.0f || _filtered);
    _has_d = params.kd != 0.0f;
  }

 private:
  PidParams _params;
  // From _params, so that a step does not compare parameters (a float comparison is ~4 us on the AVR).
  bool _filtered{false};   ///< derivative_filter_s > 0
  bool _rate_used{false};  ///< update() needs the measurement's rate (derivative on the measurement)
  bool _has_d{false};      ///< kd != 0
  float _integral{0.0f};
  float _output{0.0f};
  float _rate_filtered{0.0f};
  float _prev_error{0.0f};
  float _prev_measurement{0.0f};
  bool _has_prev_measurement{false};
  bool _has_prev_error{false};
  bool _saturated{false};
};

}  // namespace control
}  // namespace rover
