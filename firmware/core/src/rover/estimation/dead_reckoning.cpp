// SPDX-License-Identifier: MIT
#include "rover/estimation/dead_reckoning.h"

#include <math.h>

#include "rover/math/angle.h"
#include "rover/util/scalar.h"

namespace rover {
namespace estimation {

void arc_step(float yaw_rad, float v_m_s, float yaw_rate_rad_s, float dt_s, float* dx_m, float* dy_m) {
  const float half = 0.5f * yaw_rate_rad_s * dt_s;
  // sinc by its series near 0, where sinf(u)/u loses digits; 1e-3 keeps the series error < 1e-13.
  const float sinc = fabsf(half) < 1e-3f ? 1.0f - half * half * (1.0f / 6.0f) : sinf(half) / half;
  const float chord = v_m_s * dt_s * sinc;
  const float mid = yaw_rad + half;
  *dx_m = chord * cosf(mid);
  *dy_m = chord * sinf(mid);
}

DeadReckoning::DeadReckoning(const Params& params, const Pose& initial) : _params(params) { reset(initial); }

void DeadReckoning::reset(const Pose& pose) {
  _pose = pose;
  _pose.yaw_rad = math::wrap_angle_rad(pose.yaw_rad);
  _distance_m = 0.0f;
}

void DeadReckoning::predict(float v_m_s, float yaw_rate_rad_s, float dt_s) {
  if (!util::is_finite(v_m_s) || !util::is_finite(yaw_rate_rad_s) || !util::is_finite(dt_s) ||
      dt_s <= 0.0f) {
    return;
  }
  float dx = 0.0f, dy = 0.0f;
  if (_params.variant == Variant::kSeed) {
    dx = v_m_s * dt_s * cosf(_pose.yaw_rad);
    dy = v_m_s * dt_s * sinf(_pose.yaw_rad);
  } else {
    arc_step(_pose.yaw_rad, v_m_s, yaw_rate_rad_s, dt_s, &dx, &dy);
  }
  _pose.x_m += dx;
  _pose.y_m += dy;
  _pose.yaw_rad = math::wrap_angle_rad(_pose.yaw_rad + yaw_rate_rad_s * dt_s);
  _distance_m += fabsf(v_m_s) * dt_s;
}

bool DeadReckoning::update_gps(float, float, float) { return false; }

bool DeadReckoning::update_heading(float yaw_rad, float) {
  if (!util::is_finite(yaw_rad)) {
    ++_status.heading_rejected;
    return false;
  }
  _pose.yaw_rad = math::wrap_angle_rad(yaw_rad);
  ++_status.heading_accepted;
  return true;
}

}  // namespace estimation
}  // namespace rover
