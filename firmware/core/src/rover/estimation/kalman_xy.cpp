// SPDX-License-Identifier: MIT
#include "rover/estimation/kalman_xy.h"

#include <math.h>

#include "rover/estimation/dead_reckoning.h"
#include "rover/math/angle.h"
#include "rover/util/scalar.h"

namespace rover {
namespace estimation {

using math::Mat2;
using util::is_finite;
using util::square;

KalmanXy::Params KalmanXy::seed_params() {
  Params p;
  p.variant = Variant::kSeed;
  p.gate_chi2 = 0.0f;
  p.reset_after_s = 0.0f;
  p.q_floor_m2_s = 0.0f;
  return p;
}

KalmanXy::KalmanXy(const Params& params, const Pose& initial) : _params(params) { reset(initial); }

void KalmanXy::reset(const Pose& pose, float sigma_m) {
  _pose = pose;
  _pose.yaw_rad = math::wrap_angle_rad(pose.yaw_rad);
  const float s = sigma_m > 0.0f ? sigma_m : _params.initial_sigma_m;
  _p = Mat2::identity() * square(s);
  _reject_run.clear();
  _last_chi2 = 0.0f;
}

void KalmanXy::predict(float v_m_s, float yaw_rate_rad_s, float dt_s) {
  if (!is_finite(v_m_s) || !is_finite(yaw_rate_rad_s) || !is_finite(dt_s) || dt_s <= 0.0f) return;
  const float along = square(_params.sigma_v_m_s * dt_s);
  float dx = 0.0f, dy = 0.0f;
  if (_params.variant == Variant::kSeed) {
    dx = v_m_s * dt_s * cosf(_pose.yaw_rad);
    dy = v_m_s * dt_s * sinf(_pose.yaw_rad);
    _p(0, 0) += along;
    _p(1, 1) += along;
  } else {
    arc_step(_pose.yaw_rad, v_m_s, yaw_rate_rad_s, dt_s, &dx, &dy);
    // A heading error d_phi displaces the step by v T d_phi across track; rotate diag(along, across)
    // from the track frame (at the mid-step heading) into the world frame.
    const float across = square(v_m_s * _params.sigma_yaw_rad * dt_s);
    const float mid = _pose.yaw_rad + 0.5f * yaw_rate_rad_s * dt_s;
    const float c = cosf(mid), s = sinf(mid);
    const float floor = _params.q_floor_m2_s * dt_s;
    _p(0, 0) += along * c * c + across * s * s + floor;
    _p(1, 1) += along * s * s + across * c * c + floor;
    const float off = (along - across) * s * c;
    _p(0, 1) += off;
    _p(1, 0) += off;
  }
  _pose.x_m += dx;
  _pose.y_m += dy;
  _pose.yaw_rad = math::wrap_angle_rad(_pose.yaw_rad + yaw_rate_rad_s * dt_s);
  _reject_run.on_predict(dt_s);
}

bool KalmanXy::update_gps(float x_m, float y_m, float sigma_m) {
  const float sigma = sigma_m > 0.0f ? sigma_m : _params.gps_sigma_m;
  if (!is_finite(x_m) || !is_finite(y_m) || !is_finite(sigma) || !(sigma > 0.0f)) {
    ++_status.gps_rejected;
    return false;
  }
  const float r = square(sigma);
  const Mat2 rm = Mat2::identity() * r;
  math::ColVec2 nu;
  nu(0, 0) = x_m - _pose.x_m;
  nu(1, 0) = y_m - _pose.y_m;
  const Mat2 s = _p + rm;
  float d2 = 0.0f;
  if (!math::mahalanobis_sq(s, nu, &d2)) {
    ++_status.gps_rejected;
    return false;
  }
  _last_chi2 = d2;
  if (_params.gate_chi2 > 0.0f && d2 > _params.gate_chi2) {
    ++_status.gps_rejected;
    if (_reject_run.on_reject(_params.reset_after_s)) {
      _pose.x_m = x_m;
      _pose.y_m = y_m;
      _p = rm;
      _reject_run.clear();
      ++_status.gps_resets;
      return true;
    }
    return false;
  }
  // K = P S^-1; S and P are symmetric so K^T solves S K^T = P.
  math::Mat2 kt;
  if (!math::cholesky_solve(s, _p, &kt)) {
    ++_status.gps_rejected;
    return false;
  }
  const Mat2 k = kt.transpose();
  const math::ColVec2 dx = k * nu;
  _pose.x_m += dx(0, 0);
  _pose.y_m += dx(1, 0);
  const Mat2 i_k = Mat2::identity() - k;
  _p = math::sandwich(i_k, _p) + math::sandwich(k, rm);
  math::symmetrize(&_p);
  _reject_run.clear();
  ++_status.gps_accepted;
  return true;
}

bool KalmanXy::update_heading(float yaw_rad, float) {
  if (!is_finite(yaw_rad)) {
    ++_status.heading_rejected;
    return false;
  }
  _pose.yaw_rad = math::wrap_angle_rad(yaw_rad);
  ++_status.heading_accepted;
  return true;
}

}  // namespace estimation
}  // namespace rover
