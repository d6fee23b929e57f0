// SPDX-License-Identifier: MIT
#include "rover/estimation/gps_locator.h"

#include <math.h>

#include "rover/estimation/dead_reckoning.h"
#include "rover/math/angle.h"
#include "rover/util/scalar.h"

namespace rover {
namespace estimation {

using util::is_finite;

GpsLocator::Params GpsLocator::seed_params() {
  Params p;
  p.variant = Variant::kSeed;
  p.gate_m = 0.0f;
  p.reacquire_after = 0;
  return p;
}

GpsLocator::GpsLocator(const Params& params, const Pose& initial) : _params(params) { reset(initial); }

void GpsLocator::reset(const Pose& pose) {
  _start_x_m = pose.x_m;
  _start_y_m = pose.y_m;
  _yaw_rad = math::wrap_angle_rad(pose.yaw_rad);
  _dx_m = 0.0f;
  _dy_m = 0.0f;
  _samples = 0;
  _reject_run = 0;
}

Pose GpsLocator::pose() const {
  Pose p;
  p.x_m = _start_x_m + _dx_m;
  p.y_m = _start_y_m + _dy_m;
  p.yaw_rad = _yaw_rad;
  return p;
}

void GpsLocator::predict(float v_m_s, float yaw_rate_rad_s, float dt_s) {
  if (!is_finite(v_m_s) || !is_finite(yaw_rate_rad_s) || !is_finite(dt_s) || dt_s <= 0.0f) return;
  float dx = 0.0f, dy = 0.0f;
  if (_params.variant == Variant::kSeed) {
    dx = v_m_s * dt_s * cosf(_yaw_rad);
    dy = v_m_s * dt_s * sinf(_yaw_rad);
  } else {
    arc_step(_yaw_rad, v_m_s, yaw_rate_rad_s, dt_s, &dx, &dy);
  }
  _dx_m += dx;
  _dy_m += dy;
  _yaw_rad = math::wrap_angle_rad(_yaw_rad + yaw_rate_rad_s * dt_s);
}

bool GpsLocator::update_gps(float x_m, float y_m, float) {
  if (!is_finite(x_m) || !is_finite(y_m)) {
    ++_status.gps_rejected;
    return false;
  }
  const float sx = x_m - _dx_m;
  const float sy = y_m - _dy_m;
  if (_samples == 0) {
    _start_x_m = sx;
    _start_y_m = sy;
    _samples = 1;
    _reject_run = 0;
    ++_status.gps_accepted;
    return true;
  }
  const bool fading = _params.variant == Variant::kDefault;
  if (fading && _params.gate_m > 0.0f && _samples >= _params.gate_min_samples) {
    const float ex = sx - _start_x_m, ey = sy - _start_y_m;
    if (ex * ex + ey * ey > _params.gate_m * _params.gate_m) {
      ++_status.gps_rejected;
      ++_reject_run;
      if (_params.reacquire_after > 0 && _reject_run >= _params.reacquire_after) {
        // The fixes agree with each other but not with us: the old mean is stale.
        _start_x_m = sx;
        _start_y_m = sy;
        _samples = 1;
        _reject_run = 0;
        ++_status.gps_resets;
        return true;
      }
      return false;
    }
  }
  if (_samples < 0xFFFFFFFFu) ++_samples;
  uint32_t n = _samples;
  if (fading && _params.window_samples > 0 && n > _params.window_samples) n = _params.window_samples;
  const float gain = 1.0f / static_cast<float>(n);
  _start_x_m += gain * (sx - _start_x_m);
  _start_y_m += gain * (sy - _start_y_m);
  _reject_run = 0;
  ++_status.gps_accepted;
  return true;
}

bool GpsLocator::update_heading(float yaw_rad, float) {
  if (!is_finite(yaw_rad)) {
    ++_status.heading_rejected;
    return false;
  }
  _yaw_rad = math::wrap_angle_rad(yaw_rad);
  ++_status.heading_accepted;
  return true;
}

}  // namespace estimation
}  // namespace rover
