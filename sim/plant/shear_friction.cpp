// SPDX-License-Identifier: MIT
#include "sim/plant/shear_friction.h"

#include <cmath>
#include <stdexcept>

namespace rover {
namespace sim {

void gauss_legendre(int n, double* nodes, double* weights) {
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i) {
    // Chebyshev-like initial guess, then Newton on the Legendre recurrence.
    double x = std::cos(pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-16) break;
    }
    nodes[i] = x;
    weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
}

ShearFriction::ShearFriction(const PlantParams& params, int nodes) : _nodes(nodes) {
  if (nodes < 1 || nodes > kMaxNodes) throw std::invalid_argument("friction quadrature nodes must be in [1, 32]");
  _radius_m = params.wheel_radius_m;
  _half_track_m = 0.5 * params.track_m;
  _alpha_track_m = params.alpha * params.track_m;
  _p_mu_pa = params.contact_pressure_pa() * params.friction_coeff;
  _inv_shear_modulus = 1.0 / params.shear_modulus_m;

  double t[kMaxNodes], w[kMaxNodes];
  gauss_legendre(nodes, t, w);
  const double half_b = 0.5 * params.patch_width_m;
  for (int i = 0; i < nodes; ++i) {
    _x_m[i] = half_b * t[i];
    _wx[i] = half_b * w[i];
  }
  const double outer = 0.5 * params.patch_span_m, inner = 0.5 * params.patch_gap_m;
  const double bounds[2][2] = {{inner, outer}, {-outer, -inner}};
  for (int p = 0; p < 2; ++p) {
    Patch& patch = _patches[p];
    patch.y_lo_m = bounds[p][0];
    patch.y_hi_m = bounds[p][1];
    const double mid = 0.5 * (patch.y_lo_m + patch.y_hi_m), half = 0.5 * (patch.y_hi_m - patch.y_lo_m);
    for (int j = 0; j < nodes; ++j) {
      patch.y_m[j] = mid + half * t[j];
      patch.wy[j] = half * w[j];
    }
  }
}

SideForces ShearFriction::side(double v_m_s, double yaw_rate_rad_s, double omega_rad_s, int side_sign) const {
  SideForces out;
  const double tread_m_s = _radius_m * omega_rad_s;
  const double wheel_line_m = side_sign * _half_track_m;
  const bool rolling = tread_m_s != 0.0;
  double fy = 0.0, fx = 0.0, mz = 0.0;
  for (const Patch& patch : _patches) {
    // A tread point enters the patch at its leading edge: the front edge when rolling forward.
    const double entry_m = tread_m_s >= 0.0 ? patch.y_hi_m : patch.y_lo_m;
    for (int j = 0; j < _nodes; ++j) {
      const double y = patch.y_m[j];
      // j = Rot(theta)(x_c, y) - (x_c, y_e) + translation, written without the turn radius so that
      // straight motion, pivots and reversing are all regular (MODEL.md 7.2). It is affine in x_c
      // for a given y, so the trigonometry is done once per row.
      double ax = 0.0, bx = 0.0, ay = 0.0, by = 0.0;
      if (rolling) {
        const double t = (entry_m - y) / tread_m_s;  // time since touch-down, >= 0
        const double theta = yaw_rate_rad_s * t;
        const double half = 0.5 * theta;
        const double s_half = std::sin(half);
        const double sin_t = std::sin(theta), cos_t = std::cos(theta);
        // (theta/2) sinc^2(theta/2) and sinc(theta), regular at theta -> 0.
        const double half_sinc2 = std::fabs(half) > 1e-8 ? s_half * s_half / half : half;
        const double sinc_t = std::fabs(theta) > 1e-8 ? sin_t / theta : 1.0 - theta * theta / 6.0;
        ax = -2.0 * s_half * s_half;
        bx = -v_m_s * t * half_sinc2 - y * sin_t;
        ay = sin_t;
        by = v_m_s * t * sinc_t + y * cos_t - entry_m;
      }
      const double slide_x = -yaw_rate_rad_s * y;
      double row_fy = 0.0, row_fx = 0.0, row_mz = 0.0;
      for (int i = 0; i < _nodes; ++i) {
        const double xc = wheel_line_m + _x_m[i];
        const double slide_y = v_m_s + yaw_rate_rad_s * xc - tread_m_s;
        // sqrt rather than hypot: the terms are well scaled and this is the innermost loop.
        const double slide = std::sqrt(slide_x * slide_x + slide_y * slide_y);
        if (slide == 0.0) continue;  // no sliding, no shear force
        // Saturated stress when the wheel is stopped (infinite residence time).
        double tau = _p_mu_pa;
        if (rolling) {
          const double jx = ax * xc + bx, jy = ay * xc + by;
          const double jn = std::sqrt(jx * jx + jy * jy);
          tau = -_p_mu_pa * std::expm1(-jn * _inv_shear_modulus);
        }
        const double k = -tau * _wx[i] / slide;
        const double dfx = k * slide_x, dfy = k * slide_y;
        row_fy += dfy;
        row_fx += dfx;
        row_mz += xc * dfy - y * dfx;
      }
      fy += patch.wy[j] * row_fy;
      fx += patch.wy[j] * row_fx;
      mz += patch.wy[j] * row_mz;
    }
  }
  out.longitudinal_n = fy;
  out.lateral_n = fx;
  out.yaw_moment_n_m = mz;
  return out;
}

ContactForces ShearFriction::evaluate(double omega_left_rad_s, double omega_right_rad_s) const {
  const double v = 0.5 * _radius_m * (omega_left_rad_s + omega_right_rad_s);
  const double yaw_rate = _radius_m * (omega_right_rad_s - omega_left_rad_s) / _alpha_track_m;
  ContactForces out;
  out.left = side(v, yaw_rate, omega_left_rad_s, -1);
  out.right = side(v, yaw_rate, omega_right_rad_s, +1);
  return out;
}

}  // namespace sim
}  // namespace rover
