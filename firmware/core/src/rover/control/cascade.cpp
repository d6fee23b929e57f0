// SPDX-License-Identifier: MIT
#include "rover/control/cascade.h"

#include <math.h>

#include "rover/math/angle.h"
#include "rover/util/float_bits.h"
#include "rover/util/scalar.h"

namespace rover {
namespace control {

PidParams heading_pid_params(CascadeVariant variant) {
  PidParams p;
  if (variant == CascadeVariant::kSeed) {
    // Seed annex: Kd = -0.1 on the error derivative, no clamp, no anti-windup.
    p.kp = 2.0f;
    p.ki = 6.0f;
    p.kd = -0.1f;
    p.derivative_on_error = true;
    p.anti_windup = false;
    return p;
  }
  // With the inner loop as a first-order lag tau_i the heading loop is tau_i s^2 + (1 + Kd) s + Kp:
  // zeta ~ 0.6 at the measured tau_i ~ 0.39 s, overdamped at the model's 0.06 s. Ki only trims bias.
  p.kp = 3.0f;
  p.ki = 0.3f;
  p.kd = 0.3f;
  p.out_min = -2.5f;
  p.out_max = 2.5f;
  p.integral_min = -0.5f;
  p.integral_max = 0.5f;
  p.anti_windup = true;
  return p;
}

PidParams wheel_pid_params(CascadeVariant variant) {
  PidParams p;
  p.out_min = -255.0f;
  p.out_max = 255.0f;
  if (variant == CascadeVariant::kSeed) {
    p.kp = 3.0f;
    p.ki = 0.3f;
    p.kd = 1.2f;
    p.derivative_on_error = true;
    p.anti_windup = false;
    return p;
  }
  // Plant gain dw/du ~ 0.16 rad/s per PWM near u = 100 (k_w dV/du), tau_m 0.06 s (model) to 0.39 s
  // (measured): Kp 4 gives a 10 rad/s inner bandwidth on the model at 20 ms, Ti = 0.1 s. The
  // feed-forward carries the bulk, so the integral only needs +-100 PWM of authority.
  p.kp = 4.0f;
  p.ki = 40.0f;
  p.kd = 0.0f;
  p.integral_min = -100.0f;
  p.integral_max = 100.0f;
  p.anti_windup = true;
  return p;
}

AllocationParams allocation_params(CascadeVariant variant) {
  AllocationParams a;
  if (variant == CascadeVariant::kSeed) a.variant = AllocationVariant::kSeed;
  return a;
}

CascadeParams cascade_params(CascadeVariant variant) {
  CascadeParams p;
  p.allocation = allocation_params(variant);
  p.heading = heading_pid_params(variant);
  p.wheel = wheel_pid_params(variant);
  p.feedforward = variant == CascadeVariant::kDefault;
  return p;
}

Cascade::Cascade(const CascadeParams& params)
    : _params(params),
      _allocator(params.allocation),
      _pwm_map(params.pwm_map),
      _heading(params.heading),
      _left(params.wheel),
      _right(params.wheel),
      _loss_rad_s(loss_rad_s(params)),
      _inv_k_omega(1.0f / params.k_omega_rad_s_v) {}

void Cascade::set_params(const CascadeParams& params) {
  _params = params;
  _allocator.set_params(params.allocation);
  _pwm_map = PwmMap(params.pwm_map);
  _heading.set_params(params.heading);
  _left.set_params(params.wheel);
  _right.set_params(params.wheel);
  _loss_rad_s = loss_rad_s(params);
  _inv_k_omega = 1.0f / params.k_omega_rad_s_v;
}

void Cascade::reset() {
  _heading.reset();
  _left.reset();
  _right.reset();
}

float Cascade::loss_rad_s(const CascadeParams& p) {
  // Steady state of n_m (k_tau V - b_m w) = r f: the loss speed r f/(n_m b_m) is added back.
  return p.motors_per_side * p.motor_damping_nm_s_rad > 0.0f
             ? p.allocation.wheel_radius_m * p.rolling_resistance_n / (p.motors_per_side * p.motor_damping_nm_s_rad)
             : 0.0f;
}

float Cascade::feedforward_pwm(float wheel_speed_rad_s) const {
  const CascadeParams& p = _params;
  if (!util::is_finite_bits(wheel_speed_rad_s) || !(p.k_omega_rad_s_v > 0.0f)) return 0.0f;
  const float mag = fabsf(wheel_speed_rad_s);
  if (mag < p.stop_wheel_speed_rad_s) return 0.0f;
  const float volts = (mag + _loss_rad_s) * _inv_k_omega;
  return util::sign_of(wheel_speed_rad_s) * _pwm_map.pwm_for_voltage(volts);
}

SideCommand Cascade::side_step(Pid* pid, float wheel_cmd_rad_s, float wheel_meas_rad_s, float dt_s) {
  SideCommand out;
  if (fabsf(wheel_cmd_rad_s) < _params.stop_wheel_speed_rad_s) {
    // A stop request: brake rather than let the integrator hunt around zero speed.
    pid->reset();
    return out;
  }
  const float ff = _params.feedforward ? feedforward_pwm(wheel_cmd_rad_s) : 0.0f;
  const float u = pid->update(wheel_cmd_rad_s, wheel_meas_rad_s, dt_s, ff);
  out.command_pwm = u;
  out.feedforward_pwm = ff;
  // The cast is for avr-libc, whose fabsf() returns double (the same 32 bits there).
  const float mag = util::min_of(static_cast<float>(fabsf(u)), PwmMap::kPwmMax);
  out.direction = u < 0.0f ? MotorDirection::kBackward : MotorDirection::kForward;
  // Inside the dead band the motor gets 0 V anyway; say so instead of sending a useless duty cycle.
  // The integrator keeps running, so a small set-point still ends up above the band.
  if (mag < _pwm_map.params().dead_band_pwm) {
    out.pwm = 0;
  } else {
    out.pwm = static_cast<uint8_t>(mag + 0.5f);
  }
  return out;
}

CascadeOutput Cascade::update(const CascadeSetpoint& sp, const CascadeMeasurement& m, float dt_s) {
  CascadeOutput out;
  const bool inputs_ok = dt_s > 0.0f && util::is_finite_bits(dt_s) && util::is_finite_bits(sp.speed_m_s) &&
                         util::is_finite_bits(sp.heading_rad) && util::is_finite_bits(sp.yaw_rate_rad_s) &&
                         util::is_finite_bits(m.yaw_rad) && util::is_finite_bits(m.yaw_rate_rad_s) &&
                         util::is_finite_bits(m.wheel_left_rad_s) && util::is_finite_bits(m.wheel_right_rad_s);
  if (!inputs_ok || sp.mode == CascadeMode::kStop ||
      (sp.mode != CascadeMode::kHeading && sp.mode != CascadeMode::kYawRate)) {
    reset();
    return out;  // both sides brake
  }

  float yaw_rate_cmd = sp.yaw_rate_rad_s;
  if (sp.mode == CascadeMode::kHeading) {
    out.heading_error_rad = math::angle_diff_rad(sp.heading_rad, m.yaw_rad);
    yaw_rate_cmd = _heading.update_error(out.heading_error_rad, m.yaw_rate_rad_s, dt_s);
  } else {
    _heading.reset();
  }
  out.yaw_rate_cmd_rad_s = yaw_rate_cmd;
  out.wheels = _allocator.allocate(sp.speed_m_s, yaw_rate_cmd);
  out.left = side_step(&_left, out.wheels.left_rad_s, m.wheel_left_rad_s, dt_s);
  out.right = side_step(&_right, out.wheels.right_rad_s, m.wheel_right_rad_s, dt_s);
  return out;
}

}  // namespace control
}  // namespace rover
