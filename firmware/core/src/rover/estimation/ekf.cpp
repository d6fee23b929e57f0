// SPDX-License-Identifier: MIT
#include "rover/estimation/ekf.h"

#include <math.h>

#include "rover/math/angle.h"
#include "rover/util/scalar.h"

namespace rover {
namespace estimation {

using math::Mat;
using math::Mat3;
using util::is_finite;
using util::square;

namespace {
constexpr uint8_t kYaw = 2;
}  // namespace

Ekf::Params Ekf::seed_params() {
  Params p;
  p.variant = Variant::kSeed;
  p.gate = false;
  p.gps_reset_after_s = 0.0f;
  p.heading_reset_after_s = 0.0f;
  p.q_pos_m2_s = 0.0f;
  p.q_yaw_rad2_s = 0.0f;
  return p;
}

Ekf::Ekf(const Params& params, const Pose& initial) : _params(params) { reset(initial); }

void Ekf::reset(const Pose& pose, float sigma_m, float sigma_yaw_rad) {
  _x(0, 0) = pose.x_m;
  _x(1, 0) = pose.y_m;
  _x(2, 0) = math::wrap_angle_rad(pose.yaw_rad);
  const float sp = sigma_m > 0.0f ? sigma_m : _params.initial_sigma_m;
  const float sy = sigma_yaw_rad > 0.0f ? sigma_yaw_rad : _params.initial_sigma_yaw_rad;
  _gamma = Mat3::zeros();
  _gamma(0, 0) = square(sp);
  _gamma(1, 1) = square(sp);
  _gamma(2, 2) = square(sy);
  _gps_run.clear();
  _yaw_run.clear();
  _last_chi2 = 0.0f;
}

Pose Ekf::pose() const {
  Pose p;
  p.x_m = _x(0, 0);
  p.y_m = _x(1, 0);
  p.yaw_rad = _x(2, 0);
  return p;
}

void Ekf::predict(float v_m_s, float yaw_rate_rad_s, float dt_s) {
  if (!is_finite(v_m_s) || !is_finite(yaw_rate_rad_s) || !is_finite(dt_s) || dt_s <= 0.0f) return;
  const bool seed = _params.variant == Variant::kSeed;
  const float t = dt_s;
  // Mid-step heading: second-order accurate for a constant turn, where Euler errs by v T^2 w / 2.
  const float half = seed ? 0.0f : 0.5f * t * yaw_rate_rad_s;
  const float phi_m = _x(2, 0) + half;
  const float c = cosf(phi_m), s = sinf(phi_m);

  Mat3 a = Mat3::identity();
  a(0, 2) = -t * v_m_s * s;
  a(1, 2) = t * v_m_s * c;
  Mat<3, 2> g = Mat<3, 2>::zeros();
  g(0, 0) = t * c;
  g(1, 0) = t * s;
  if (!seed) {
    g(0, 1) = -t * v_m_s * s * 0.5f * t;
    g(1, 1) = t * v_m_s * c * 0.5f * t;
  }
  g(2, 1) = t;
  math::Mat2 qu = math::Mat2::zeros();
  qu(0, 0) = square(_params.sigma_v_m_s);
  qu(1, 1) = square(_params.sigma_gyro_rad_s);

  _gamma = math::sandwich(a, _gamma) + math::sandwich(g, qu);
  _gamma(0, 0) += _params.q_pos_m2_s * t;
  _gamma(1, 1) += _params.q_pos_m2_s * t;
  _gamma(2, 2) += _params.q_yaw_rad2_s * t;
  math::symmetrize(&_gamma);

  _x(0, 0) += t * v_m_s * c;
  _x(1, 0) += t * v_m_s * s;
  _x(2, 0) = math::wrap_angle_rad(_x(2, 0) + t * yaw_rate_rad_s);
  _gps_run.on_predict(t);
  _yaw_run.on_predict(t);
}

template <uint8_t M>
Ekf::UpdateResult Ekf::update_rows(const uint8_t* idx, const float* y, const float* var) {
  Mat<M, 1> nu;
  Mat<M, M> s;
  Mat<M, 3> cg;  // C Gamma: the selected rows of Gamma
  Mat<M, M> r = Mat<M, M>::zeros();
  for (uint8_t i = 0; i < M; ++i) {
    const uint8_t row = idx[i];
    float innov = y[i] - _x(row, 0);
    if (row == kYaw) innov = math::wrap_angle_rad(innov);
    nu(i, 0) = innov;
    r(i, i) = var[i];
    for (uint8_t j = 0; j < 3; ++j) cg(i, j) = _gamma(row, j);
    for (uint8_t j = 0; j < M; ++j) s(i, j) = _gamma(row, idx[j]);
  }
  s += r;

  float d2 = 0.0f;
  if (!math::mahalanobis_sq(s, nu, &d2)) return UpdateResult::kInvalid;
  _last_chi2 = d2;
  if (_params.gate && d2 > chi2_gate_99(M)) return UpdateResult::kRejected;

  // K = Gamma C^T S^-1, so K^T = S^-1 (C Gamma) because Gamma and S are symmetric.
  Mat<M, 3> kt;
  if (!math::cholesky_solve(s, cg, &kt)) return UpdateResult::kInvalid;
  const Mat<3, M> k = kt.transpose();
  const Mat<3, 1> dx = k * nu;
  for (uint8_t j = 0; j < 3; ++j) _x(j, 0) += dx(j, 0);
  _x(2, 0) = math::wrap_angle_rad(_x(2, 0));

  Mat3 i_kc = Mat3::identity();
  for (uint8_t i = 0; i < 3; ++i)
    for (uint8_t m = 0; m < M; ++m) i_kc(i, idx[m]) -= k(i, m);
  // Joseph form: stays symmetric positive-definite under rounding and any gain.
  _gamma = math::sandwich(i_kc, _gamma) + math::sandwich(k, r);
  math::symmetrize(&_gamma);
  return UpdateResult::kAccepted;
}

Ekf::UpdateResult Ekf::update(uint8_t rows, const float y[3], const float sigma[3]) {
  uint8_t idx[3];
  float yy[3];
  float var[3];
  uint8_t m = 0;
  for (uint8_t j = 0; j < 3; ++j) {
    if (!(rows & (1u << j))) continue;
    if (!is_finite(y[j]) || !is_finite(sigma[j]) || !(sigma[j] > 0.0f)) {
      count(rows, UpdateResult::kInvalid);
      return UpdateResult::kInvalid;
    }
    idx[m] = j;
    yy[m] = y[j];
    var[m] = square(sigma[j]);
    ++m;
  }
  UpdateResult result = UpdateResult::kInvalid;
  if (m == 1) result = update_rows<1>(idx, yy, var);
  if (m == 2) result = update_rows<2>(idx, yy, var);
  if (m == 3) result = update_rows<3>(idx, yy, var);

  const bool has_pos = (rows & kRowsGps) != 0;
  const bool has_yaw = (rows & kRowYaw) != 0;
  if (result == UpdateResult::kAccepted) {
    if (has_pos) _gps_run.clear();
    if (has_yaw) _yaw_run.clear();
  } else if (result == UpdateResult::kRejected) {
    const bool reset_pos = has_pos && _gps_run.on_reject(_params.gps_reset_after_s);
    const bool reset_yaw = has_yaw && _yaw_run.on_reject(_params.heading_reset_after_s);
    if (reset_pos || reset_yaw) {
      // Re-initialise the measured states on the measurement and decorrelate them from the rest:
      // the covariance stays block-diagonal positive-definite.
      for (uint8_t i = 0; i < m; ++i) {
        const uint8_t row = idx[i];
        if ((row == kYaw && !reset_yaw) || (row != kYaw && !reset_pos)) continue;
        _x(row, 0) = row == kYaw ? math::wrap_angle_rad(yy[i]) : yy[i];
        for (uint8_t j = 0; j < 3; ++j) {
          _gamma(row, j) = 0.0f;
          _gamma(j, row) = 0.0f;
        }
        _gamma(row, row) = var[i];
      }
      if (reset_pos) {
        _gps_run.clear();
        ++_status.gps_resets;
      }
      if (reset_yaw) {
        _yaw_run.clear();
        ++_status.heading_resets;
      }
      result = UpdateResult::kReset;
    }
  }
  count(rows, result);
  return result;
}

void Ekf::count(uint8_t rows, UpdateResult result) {
  const bool ok = result == UpdateResult::kAccepted || result == UpdateResult::kReset;
  if (rows & kRowsGps) {
    if (ok) {
      ++_status.gps_accepted;
    } else {
      ++_status.gps_rejected;
    }
  }
  if (rows & kRowYaw) {
    if (ok) {
      ++_status.heading_accepted;
    } else {
      ++_status.heading_rejected;
    }
  }
}

bool Ekf::update_gps(float x_m, float y_m, float sigma_m) {
  const float sg = sigma_m > 0.0f ? sigma_m : _params.gps_sigma_m;
  const float y[3] = {x_m, y_m, 0.0f};
  const float sigma[3] = {sg, sg, 1.0f};
  const UpdateResult r = update(kRowsGps, y, sigma);
  return r == UpdateResult::kAccepted || r == UpdateResult::kReset;
}

bool Ekf::update_heading(float yaw_rad, float sigma_rad) {
  const float sh = sigma_rad > 0.0f ? sigma_rad : _params.heading_sigma_rad;
  const float y[3] = {0.0f, 0.0f, yaw_rad};
  const float sigma[3] = {1.0f, 1.0f, sh};
  const UpdateResult r = update(kRowYaw, y, sigma);
  return r == UpdateResult::kAccepted || r == UpdateResult::kReset;
}

}  // namespace estimation
}  // namespace rover
