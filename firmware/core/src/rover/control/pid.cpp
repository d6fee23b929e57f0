// SPDX-License-Identifier: MIT
#include "rover/control/pid.h"

#include "rover/util/float_bits.h"
#include "rover/util/scalar.h"

namespace rover {
namespace control {

float Pid::update(float setpoint, float measurement, float dt_s, float feedforward) {
  if (!(dt_s > 0.0f) || !util::is_finite_bits(setpoint) || !util::is_finite_bits(measurement)) return _output;
  // The measurement's rate feeds only the derivative term (and its filter): without them (the wheel
  // PI) the division is skipped, ~30 us per wheel and step on the AVR.
  const float rate = _rate_used && _has_prev_measurement ? (measurement - _prev_measurement) / dt_s : 0.0f;
  _prev_measurement = measurement;
  _has_prev_measurement = true;
  return update_error(setpoint - measurement, rate, dt_s, feedforward);
}

float Pid::update_with_rate(float setpoint, float measurement, float measurement_rate, float dt_s,
                            float feedforward) {
  if (!util::is_finite_bits(setpoint) || !util::is_finite_bits(measurement)) return _output;
  return update_error(setpoint - measurement, measurement_rate, dt_s, feedforward);
}

float Pid::update_error(float error, float measurement_rate, float dt_s, float feedforward) {
  if (!(dt_s > 0.0f) || !util::is_finite_bits(error) || !util::is_finite_bits(measurement_rate) ||
      !util::is_finite_bits(feedforward) || !util::is_finite_bits(dt_s)) {
    return _output;
  }
  const PidParams& p = _params;

  // The D input: -d(measurement)/dt by default (no kick on set-point steps or angle wraps);
  // the seed differentiates the error instead.
  float d_input;
  if (p.derivative_on_error) {
    d_input = _has_prev_error ? (error - _prev_error) / dt_s : 0.0f;
  } else {
    d_input = -measurement_rate;
  }
  if (_filtered && _has_prev_error) {
    _rate_filtered += (d_input - _rate_filtered) * (dt_s / (p.derivative_filter_s + dt_s));
  } else {
    _rate_filtered = d_input;
  }
  _prev_error = error;
  _has_prev_error = true;

  // Without a D gain (the wheel PI) its product and sum are skipped: ~20 us per call on the AVR.
  const float d_term = _has_d ? p.kd * _rate_filtered : 0.0f;
  const float increment = p.ki * error * dt_s;
  const float candidate = util::clamp(_integral + increment, p.integral_min, p.integral_max);
  float unclamped = feedforward + p.kp * error + candidate;
  if (_has_d) unclamped += d_term;

  // Conditional integration: integrate unless that would push further into the active clamp.
  // The increment's sign from its bits (a float comparison is a library call on the AVR).
  const uint32_t inc_bits = util::float_bits(increment);
  const uint32_t inc_magnitude = inc_bits & 0x7FFFFFFFu;
  const bool inc_signed = inc_magnitude != 0 && inc_magnitude <= 0x7F800000u;  // not +-0, not NaN
  const bool inc_positive = inc_signed && (inc_bits & 0x80000000u) == 0;
  const bool inc_negative = inc_signed && (inc_bits & 0x80000000u) != 0;
  const bool pushing_up = inc_positive && unclamped > p.out_max;
  const bool pushing_down = inc_negative && unclamped < p.out_min;
  const bool integrate = !p.anti_windup || !(pushing_up || pushing_down);
  if (integrate) _integral = candidate;

  // The same sum as `unclamped` when the candidate was taken (most steps): not added up again.
  const float total = integrate ? unclamped : feedforward + p.kp * error + _integral + d_term;
  const bool below = total < p.out_min, above = p.out_max < total;
  _output = below ? p.out_min : (above ? p.out_max : total);  // util::clamp, sharing the tests
  _saturated = above || below;
  return _output;
}

void Pid::reset() {
  _integral = 0.0f;
  _output = 0.0f;
  _rate_filtered = 0.0f;
  _prev_error = 0.0f;
  _prev_measurement = 0.0f;
  _has_prev_measurement = false;
  _has_prev_error = false;
  _saturated = false;
}

void Pid::set_integral(float integral) {
  if (!util::is_finite_bits(integral)) return;
  _integral = util::clamp(integral, _params.integral_min, _params.integral_max);
}

}  // namespace control
}  // namespace rover
