// SPDX-License-Identifier: MIT
#include "rover/estimation/heading_fusion.h"

#include <math.h>

#include "rover/util/flash.h"
#include "rover/util/scalar.h"

namespace rover {
namespace estimation {

using math::wrap_angle_rad;

HeadingFusion::Params HeadingFusion::seed_params() {
  Params p = util::flash_default<Params>();
  p.variant = Variant::kSeed;
  p.gyro_deadband_rad_s = math::deg_to_rad(1.0f);
  p.gate_rad = math::deg_to_rad(15.0f);
  p.bias_gain_per_s2 = 0.0f;
  p.reopen_after_s = 0.0f;
  return p;
}

HeadingFusion::HeadingFusion(const Params& params) : _params(params) { clear(); }

void HeadingFusion::clear() {
  _yaw_rad = 0.0f;
  _bias_rad_s = _params.initial_bias_rad_s;
  _rate_rad_s = 0.0f;
  _initialised = !_params.init_from_compass;
  _status = HeadingFusionStatus();
  _since_compass_s = 0.0f;
  clear_run();
}

void HeadingFusion::reset(float yaw_rad) {
  _yaw_rad = util::is_finite(yaw_rad) ? wrap_angle_rad(yaw_rad) : 0.0f;
  _bias_rad_s = _params.initial_bias_rad_s;
  _initialised = true;
  _since_compass_s = 0.0f;
  clear_run();
}

void HeadingFusion::set_bias_rad_s(float bias_rad_s) {
  if (!util::is_finite(bias_rad_s)) return;
  _bias_rad_s = util::clamp(bias_rad_s, -_params.max_bias_rad_s, _params.max_bias_rad_s);
}

void HeadingFusion::clear_run() {
  _in_run = false;
  _run_s = 0.0f;
  _run_ref_rad = 0.0f;
  _run_min_rad = 0.0f;
  _run_max_rad = 0.0f;
}

float HeadingFusion::step(float gyro_rate_rad_s, float compass_yaw_rad, bool compass_valid, float dt_s) {
  // A bad time step or gyro sample must not poison the state: predict nothing for it.
  if (!util::is_finite(dt_s) || dt_s < 0.0f) dt_s = 0.0f;
  if (!util::is_finite(gyro_rate_rad_s)) gyro_rate_rad_s = _bias_rad_s;

  float rate = gyro_rate_rad_s - (_params.variant == Variant::kDefault ? _bias_rad_s : 0.0f);
  if (fabsf(rate) < _params.gyro_deadband_rad_s) rate = 0.0f;
  _rate_rad_s = rate;
  _yaw_rad = wrap_angle_rad(_yaw_rad + rate * dt_s);

  const bool usable = compass_valid && util::is_finite(compass_yaw_rad);
  _status.last_accepted = false;
  // The compass comes slower than the gyro (15 Hz against 100 Hz): its correction gains act on the
  // time since the previous compass reading, not on this gyro step, or they would be cut by the
  // ratio of the two rates.
  _since_compass_s += dt_s;
  if (!usable) {
    ++_status.compass_invalid;
    return _yaw_rad;
  }
  const float compass_dt_s = _since_compass_s;
  _since_compass_s = 0.0f;
  if (!_initialised) {
    reset(compass_yaw_rad);
    ++_status.compass_accepted;
    _status.last_accepted = true;
    return _yaw_rad;
  }
  const float innovation = wrap_angle_rad(compass_yaw_rad - _yaw_rad);
  if (fabsf(innovation) < _params.gate_rad) {
    accept(innovation, compass_dt_s);
  } else {
    reject(innovation, compass_dt_s);
  }
  return _yaw_rad;
}

void HeadingFusion::accept(float innovation_rad, float dt_s) {
  ++_status.compass_accepted;
  _status.last_accepted = true;
  clear_run();
  if (_params.variant == Variant::kSeed) {
    _yaw_rad = wrap_angle_rad(_yaw_rad + innovation_rad);  // the compass value itself
    return;
  }
  // Gains times dt are clamped to 1 so a long gap between steps cannot overshoot.
  const float k_yaw = util::clamp(_params.yaw_gain_per_s * dt_s, 0.0f, 1.0f);
  _yaw_rad = wrap_angle_rad(_yaw_rad + k_yaw * innovation_rad);
  const float k_bias = util::max_of(_params.bias_gain_per_s2 * dt_s, 0.0f);
  _bias_rad_s = util::clamp(_bias_rad_s - k_bias * innovation_rad, -_params.max_bias_rad_s,
                            _params.max_bias_rad_s);
}

void HeadingFusion::reject(float innovation_rad, float dt_s) {
  if (!(_params.reopen_after_s > 0.0f)) {
    ++_status.compass_rejected;
    return;
  }
  if (!_in_run) {
    ++_status.compass_rejected;
    _in_run = true;
    _run_s = 0.0f;
    _run_ref_rad = innovation_rad;
    _run_min_rad = 0.0f;
    _run_max_rad = 0.0f;
    return;
  }
  _run_s += dt_s;
  const float rel = wrap_angle_rad(innovation_rad - _run_ref_rad);
  _run_min_rad = util::min_of(_run_min_rad, rel);
  _run_max_rad = util::max_of(_run_max_rad, rel);
  if (_run_s < _params.reopen_after_s) {
    ++_status.compass_rejected;
    return;
  }
  if (_run_max_rad - _run_min_rad <= _params.reopen_spread_rad) {
    // Consistent offset for the whole run: the compass is right and our heading is not.
    _yaw_rad = wrap_angle_rad(_yaw_rad + innovation_rad);
    ++_status.reopened;
    _status.last_accepted = true;
    clear_run();
  } else {
    // The offset moved around (a local disturbance): start a new run from this reading.
    ++_status.compass_rejected;
    _run_s = 0.0f;
    _run_ref_rad = innovation_rad;
    _run_min_rad = 0.0f;
    _run_max_rad = 0.0f;
  }
}

}  // namespace estimation
}  // namespace rover
