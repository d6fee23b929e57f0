// SPDX-License-Identifier: MIT
#include "rover/estimation/ekf.h"

#include <math.h>

#include "rover/math/angle.h"
#include "rover/math/vec2.h"
#include "rover/util/float_bits.h"
#include "rover/util/scalar.h"

namespace rover {
namespace estimation {

using math::Mat;
using math::Mat3;
using util::is_finite_bits;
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
  _pending.active = false;
  _pending.trig_valid = false;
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
  if (!is_finite_bits(v_m_s) || !is_finite_bits(yaw_rate_rad_s) || !is_finite_bits(dt_s) || dt_s <= 0.0f) return;
  settle();  // an earlier prediction's covariance first
  const bool seed = _params.variant == Variant::kSeed;
  const float t = dt_s;
  // Mid-step heading: second-order accurate for a constant turn, where Euler errs by v T^2 w / 2.
  const float half = seed ? 0.0f : 0.5f * t * yaw_rate_rad_s;
  const float phi_m = _x(2, 0) + half;
  const float c = cosf(phi_m), s = sinf(phi_m);
  const float tv = t * v_m_s;
  // The covariance is propagated when it is next needed (settle()): the state is what the caller
  // wants at once, and the propagation is most of the cost (~0.6 ms on the AVR). The values are
  // the same either way, it depends only on these and on Gamma, which nothing changes meanwhile.
  _pending.t = t;
  _pending.tv = tv;
  _pending.c = c;
  _pending.s = s;
  _pending.active = true;
  _pending.rest_rad = t * yaw_rate_rad_s - half;
  _pending.trig_valid = true;

  _x(0, 0) += tv * c;
  _x(1, 0) += tv * s;
  _x(2, 0) = math::wrap_angle_rad(_x(2, 0) + t * yaw_rate_rad_s);
  _gps_run.on_predict(t);
  _yaw_run.on_predict(t);
}

void Ekf::settle() const {
  if (!_pending.active) return;
  _pending.active = false;
  const bool seed = _params.variant == Variant::kSeed;
  const float t = _pending.t, tv = _pending.tv, c = _pending.c, s = _pending.s;
  // Gamma- = A Gamma A^T + G Q G^T written out: A = I + a02 e0 e2^T + a12 e1 e2^T and Q is
  // diagonal, so the 3x3 products (about 110 multiplications, ~1.5 ms on the AVR) shrink to ~25.
  // Gamma is symmetric: the upper triangle is computed and mirrored.
  const float a02 = -tv * s, a12 = tv * c;
  const float g00 = t * c, g10 = t * s;  // G column 0 (speed); G(2, 0) = 0
  const float g01 = seed ? 0.0f : a02 * 0.5f * t, g11 = seed ? 0.0f : a12 * 0.5f * t;  // column 1 (gyro)
  const float g21 = t;
  float(&m)[3][3] = _gamma.data;
  // B = A Gamma: rows 0 and 1 gain a multiple of row 2.
  const float b00 = m[0][0] + a02 * m[2][0], b01 = m[0][1] + a02 * m[2][1], b02 = m[0][2] + a02 * m[2][2];
  const float b11 = m[1][1] + a12 * m[2][1], b12 = m[1][2] + a12 * m[2][2];
  // B A^T: columns 0 and 1 gain a multiple of column 2.
  float p00 = b00 + a02 * b02, p01 = b01 + a12 * b02, p02 = b02;
  float p11 = b11 + a12 * b12, p12 = b12, p22 = m[2][2];
  // + G diag(qv, qg) G^T
  const float qv = square(_params.sigma_v_m_s), qg = square(_params.sigma_gyro_rad_s);
  const float hv0 = qv * g00, hv1 = qv * g10;
  const float hg0 = qg * g01, hg1 = qg * g11, hg2 = qg * g21;
  p00 += hv0 * g00 + hg0 * g01;
  p01 += hv0 * g10 + hg0 * g11;
  p02 += hg0 * g21;
  p11 += hv1 * g10 + hg1 * g11;
  p12 += hg1 * g21;
  p22 += hg2 * g21;
  const float q_pos = _params.q_pos_m2_s * t;
  p00 += q_pos;
  p11 += q_pos;
  p22 += _params.q_yaw_rad2_s * t;
  m[0][0] = p00;
  m[1][1] = p11;
  m[2][2] = p22;
  m[0][1] = m[1][0] = p01;
  m[0][2] = m[2][0] = p02;
  m[1][2] = m[2][1] = p12;
}

template <uint8_t M>
Ekf::UpdateResult Ekf::update_rows(const uint8_t* idx, const float* y, const float* var) {
  Mat<M, 1> nu;
  Mat<M, M> s;
  Mat<M, 3> cg;  // C Gamma: the selected rows of Gamma
  for (uint8_t i = 0; i < M; ++i) {
    const uint8_t row = idx[i];
    float innov = y[i] - _x(row, 0);
    if (row == kYaw) innov = math::wrap_angle_rad(innov);
    nu(i, 0) = innov;
    for (uint8_t j = 0; j < 3; ++j) cg(i, j) = _gamma(row, j);
    for (uint8_t j = 0; j < M; ++j) s(i, j) = _gamma(row, idx[j]);
  }
  for (uint8_t i = 0; i < M; ++i) s(i, i) += var[i];

  // One Cholesky factor for the gate and the gain.
  Mat<M, M> l;
  if (!math::cholesky(s, &l)) return UpdateResult::kInvalid;
  const float d2 = math::mahalanobis_sq_factored(l, nu);
  _last_chi2 = d2;
  if (_params.gate && d2 > chi2_gate_99(M)) return UpdateResult::kRejected;

  // K = Gamma C^T S^-1, so K^T = S^-1 (C Gamma) because Gamma and S are symmetric.
  const Mat<M, 3> kt = math::cholesky_solve_factored(l, cg);
  const Mat<3, M> k = kt.transpose();
  const Mat<3, 1> dx = k * nu;
  for (uint8_t j = 0; j < 3; ++j) _x(j, 0) += dx(j, 0);
  _x(2, 0) = math::wrap_angle_rad(_x(2, 0));

  // Joseph form, (I - KC) Gamma (I - KC)^T + K R K^T: stays symmetric positive-definite under
  // rounding and any gain. Factored as B = Gamma - K (C Gamma), W = B C^T - K R, Gamma+ = B - W K^T
  // (upper triangle, mirrored): 18 M multiplications instead of the two 3x3 sandwiches' ~120.
  Mat3 bm;
  for (uint8_t i = 0; i < 3; ++i) {
    for (uint8_t j = 0; j < 3; ++j) {
      float acc = _gamma(i, j);
      for (uint8_t q = 0; q < M; ++q) acc -= k(i, q) * cg(q, j);
      bm(i, j) = acc;
    }
  }
  Mat<3, M> w;
  for (uint8_t i = 0; i < 3; ++i)
    for (uint8_t q = 0; q < M; ++q) w(i, q) = bm(i, idx[q]) - k(i, q) * var[q];
  for (uint8_t i = 0; i < 3; ++i) {
    for (uint8_t j = i; j < 3; ++j) {
      float acc = bm(i, j);
      for (uint8_t q = 0; q < M; ++q) acc -= w(i, q) * k(j, q);
      _gamma(i, j) = acc;
      _gamma(j, i) = acc;
    }
  }
  return UpdateResult::kAccepted;
}

bool Ekf::heading_cos_sin(float* cos_yaw, float* sin_yaw) const {
  const float r = _pending.rest_rad;
  if (!_pending.trig_valid || !(util::abs_of(r) < 0.25f)) return false;
  // cos/sin of the small rest by their series: to r^4 / r^5 (below 4e-7 for |r| < 0.25); the
  // usual rest, half a frame's turn (|r| <= 0.025 at 2.5 rad/s), needs only r^2 / r^3 (below
  // 4e-8 for |r| < 0.03), two multiplications and two additions less on the AVR.
  const float r2 = r * r;
  float c_tail = -0.5f, s_tail = -1.0f / 6.0f;
  if (!(util::abs_of(r) < 0.03f)) {
    c_tail += r2 * (1.0f / 24.0f);
    s_tail += r2 * (1.0f / 120.0f);
  }
  const float cr = 1.0f + r2 * c_tail;
  const float sr = r * (1.0f + r2 * s_tail);
  const math::Vec2 u = math::Vec2(_pending.c, _pending.s).rotated(cr, sr);
  *cos_yaw = u.x;
  *sin_yaw = u.y;
  return true;
}

Ekf::UpdateResult Ekf::update(uint8_t rows, const float y[3], const float sigma[3]) {
  settle();
  _pending.trig_valid = false;  // the update moves the heading
  uint8_t idx[3];
  float yy[3];
  float var[3];
  uint8_t m = 0;
  for (uint8_t j = 0; j < 3; ++j) {
    if (!(rows & (1u << j))) continue;
    if (!is_finite_bits(y[j]) || !is_finite_bits(sigma[j]) || !(sigma[j] > 0.0f)) {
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
