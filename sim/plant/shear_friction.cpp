// SPDX-License-Identifier: MIT
#include "sim/plant/shear_friction.h"

#include <cmath>
#include <cstdint>
#include <cstring>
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

namespace {

// expm1(x) for x <= 0 (NaN propagates, -inf gives -1), within 1 ulp of std::expm1, written
// without branches or calls so that the quadrature loop below vectorises: x = k ln2 + r with
// |r| <= ln2/2, expm1(x) = 2^k expm1(r) + (2^k - 1), expm1(r) by its Taylor series to r^13
// (truncation below 2e-17 relative).
__attribute__((always_inline)) inline double expm1_nonpositive(double x) {
  x = x < -60.0 ? -60.0 : x;  // expm1(-60) is -1 to double precision; keeps 2^k a normal number
  const double kInvLn2 = 1.4426950408889634;
  const double kLn2Hi = 6.93147180369123816490e-01;  // fdlibm's split: k * kLn2Hi is exact
  const double kLn2Lo = 1.90821492927058770002e-10;
  const double kShift = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to the nearest integer
  const double t = x * kInvLn2 + kShift;
  const double k = t - kShift;
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  // Taylor coefficients 1/n!, n = 2..13, evaluated by Estrin's scheme (short dependency chains:
  // the node loop is latency-bound).
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double q01 = 1.0 / 2.0 + r * (1.0 / 6.0);
  const double q23 = 1.0 / 24.0 + r * (1.0 / 120.0);
  const double q45 = 1.0 / 720.0 + r * (1.0 / 5040.0);
  const double q67 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
  const double q89 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
  const double q1011 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const double q03 = q01 + r2 * q23;
  const double q47 = q45 + r2 * q67;
  const double q811 = q89 + r2 * q1011;
  const double q07 = q03 + r4 * q47;
  const double q = q07 + r8 * q811;  // sum of r^(n-2)/n!, n = 2..13
  const double p = r + r2 * q;
  // 2^k from the integer in t's low mantissa bits (two's complement, |k| < 2^51).
  std::uint64_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  bits = (bits + 1023u) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return scale * p + (scale - 1.0);
}

// sin and cos of |x| <= pi/4 by their Taylor series to x^17 / x^18 (truncation < 1e-19), for the
// vectorised row loop; larger angles are redone with libm.
constexpr double kSmallAngleRad = 0.7853981633974483;
__attribute__((always_inline)) inline void sincos_small(double x, double* s, double* c) {
  const double x2 = x * x;
  double ps = 1.0 / 355687428096000.0;
  ps = ps * x2 - 1.0 / 1307674368000.0;
  ps = ps * x2 + 1.0 / 6227020800.0;
  ps = ps * x2 - 1.0 / 39916800.0;
  ps = ps * x2 + 1.0 / 362880.0;
  ps = ps * x2 - 1.0 / 5040.0;
  ps = ps * x2 + 1.0 / 120.0;
  ps = ps * x2 - 1.0 / 6.0;
  *s = x + x * x2 * ps;
  double pc = 1.0 / 6402373705728000.0;
  pc = pc * x2 - 1.0 / 20922789888000.0;
  pc = pc * x2 + 1.0 / 87178291200.0;
  pc = pc * x2 - 1.0 / 479001600.0;
  pc = pc * x2 + 1.0 / 3628800.0;
  pc = pc * x2 - 1.0 / 40320.0;
  pc = pc * x2 + 1.0 / 720.0;
  pc = pc * x2 - 1.0 / 24.0;
  pc = pc * x2 + 0.5;
  *c = 1.0 - x2 * pc;
}

struct PatchView {
  double y_lo_m, y_hi_m;
  const double* y_m;
  const double* wy;
};

struct KernelArgs {
  double radius_m, half_track_m, p_mu_pa, inv_shear_modulus;
  int nodes;
  const double* x_m;
  const double* wx;
  PatchView patches[2];
};

/// Row terms of the shear displacement j = (ax x_c + bx, ay x_c + by) for a row at y whose tread
/// points touched down t seconds ago (theta = yaw rate * t), from sin/cos of theta/2.
struct RowTerms {
  double ax, bx, ay, by;
};
__attribute__((always_inline)) inline RowTerms row_terms(double v_m_s, double y, double entry_m, double t,
                                                         double theta, double s_half, double c_half) {
  const double sin_t = 2.0 * s_half * c_half, cos_t = 1.0 - 2.0 * s_half * s_half;
  // (theta/2) sinc^2(theta/2) = 2 sin^2(theta/2) / theta and sinc(theta), regular at theta -> 0:
  // the series below 2e-8 rad (one division, by a harmless 1 there, keeps the loop branch-free).
  const bool tiny = !(std::fabs(theta) > 2e-8);
  const double inv_theta = 1.0 / (tiny ? 1.0 : theta);
  const double half_sinc2 = tiny ? 0.5 * theta : 2.0 * s_half * s_half * inv_theta;
  const double sinc_t = tiny ? 1.0 - theta * theta / 6.0 : sin_t * inv_theta;
  RowTerms r;
  r.ax = -2.0 * s_half * s_half;
  r.bx = -v_m_s * t * half_sinc2 - y * sin_t;
  r.ay = sin_t;
  r.by = v_m_s * t * sinc_t + y * cos_t - entry_m;
  return r;
}

// The quadrature of ShearFriction::side (MODEL.md 7.2-7.4). N > 0 fixes the node count at compile
// time; N == 0 takes a.nodes. kAll = false computes the longitudinal force only (all the plant
// needs); its value is the same either way. Three vectorisable passes: per row (2 patches x n rows)
// the affine map of the shear displacement; per node the weighted stress over sliding speed,
// accumulated per lateral node across the rows; the n accumulators summed in node order. No sum
// runs across vector lanes, so every instruction-set clone gives the same bits.
// Always inlined: each target clone of side_dispatch must compile it for its own instruction set.
template <int N, bool kAll>
__attribute__((always_inline)) inline SideForces side_kernel(const KernelArgs& a, double v_m_s, double yaw_rate_rad_s,
                                                             double omega_rad_s, int side_sign) {
  constexpr int kMax = ShearFriction::kMaxNodes;
  constexpr int kRows = 2 * kMax;
  const int n = N > 0 ? N : a.nodes;
  const int rows = 2 * n;
  const double tread_m_s = a.radius_m * omega_rad_s;
  const double wheel_line_m = side_sign * a.half_track_m;
  const bool rolling = tread_m_s != 0.0;
  const double minus_p_mu_pa = -a.p_mu_pa, minus_inv_k = -a.inv_shear_modulus;

  // Per lateral node: position and longitudinal sliding speed (the same in every row).
  double xc[kMax], slide_y[kMax], slide_y2[kMax];
  for (int i = 0; i < n; ++i) {
    xc[i] = wheel_line_m + a.x_m[i];
    slide_y[i] = v_m_s + yaw_rate_rad_s * xc[i] - tread_m_s;
    slide_y2[i] = slide_y[i] * slide_y[i];
  }

  // Pass 1, per row. A tread point enters a patch at its leading edge: the front edge when
  // rolling forward. j = Rot(theta)(x_c, y) - (x_c, y_e) + translation, written without the turn
  // radius so that straight motion, pivots and reversing are all regular (MODEL.md 7.2); it is
  // affine in x_c for a given y, so the trigonometry is done once per row.
  double row_y[kRows], row_wy[kRows], row_entry[kRows], row_sx[kRows];
  double row_ax[kRows], row_bx[kRows], row_ay[kRows], row_by[kRows];
  for (int p = 0; p < 2; ++p) {
    const PatchView& patch = a.patches[p];
    const double entry_m = tread_m_s >= 0.0 ? patch.y_hi_m : patch.y_lo_m;
    for (int j = 0; j < n; ++j) {
      row_y[p * n + j] = patch.y_m[j];
      row_wy[p * n + j] = patch.wy[j];
      row_entry[p * n + j] = entry_m;
    }
  }
  for (int r = 0; r < rows; ++r) row_sx[r] = -yaw_rate_rad_s * row_y[r];
  if (rolling) {
    const double inv_tread = 1.0 / tread_m_s;
    int large = 0;
    for (int r = 0; r < rows; ++r) {
      const double t = (row_entry[r] - row_y[r]) * inv_tread;  // time since touch-down, >= 0
      const double theta = yaw_rate_rad_s * t;
      double s_half, c_half;
      sincos_small(0.5 * theta, &s_half, &c_half);
      const RowTerms rt = row_terms(v_m_s, row_y[r], row_entry[r], t, theta, s_half, c_half);
      row_ax[r] = rt.ax;
      row_bx[r] = rt.bx;
      row_ay[r] = rt.ay;
      row_by[r] = rt.by;
      large += std::fabs(0.5 * theta) <= kSmallAngleRad ? 0 : 1;
    }
    if (large > 0) {  // fast pivots on slow treads: half angles beyond the series' range
      for (int r = 0; r < rows; ++r) {
        const double t = (row_entry[r] - row_y[r]) * inv_tread;
        const double theta = yaw_rate_rad_s * t;
        if (std::fabs(0.5 * theta) <= kSmallAngleRad) continue;
        double s_half, c_half;
        sincos(0.5 * theta, &s_half, &c_half);
        const RowTerms rt = row_terms(v_m_s, row_y[r], row_entry[r], t, theta, s_half, c_half);
        row_ax[r] = rt.ax;
        row_bx[r] = rt.bx;
        row_ay[r] = rt.ay;
        row_by[r] = rt.by;
      }
    }
  }

  // Pass 2, per node: stress tau over sliding speed, times both weights; 0 where nothing slides
  // (no shear force there). The stress saturates when the wheel is stopped (infinite residence time).
  double acc_fy[kMax], acc_fx[kMax], acc_mz[kMax];
  for (int i = 0; i < n; ++i) acc_fy[i] = acc_fx[i] = acc_mz[i] = 0.0;
  const double p_mu_pa = a.p_mu_pa;
  const double* const wx = a.wx;
  for (int r = 0; r < rows; ++r) {
    const double y = row_y[r], wy = row_wy[r], slide_x = row_sx[r];
    const double slide_x2 = slide_x * slide_x;
    if (rolling) {
      const double ax = row_ax[r], bx = row_bx[r], ay = row_ay[r], by = row_by[r];
      for (int i = 0; i < n; ++i) {
        const double slide2 = slide_x2 + slide_y2[i];
        const double jx = ax * xc[i] + bx, jy = ay * xc[i] + by;
        const double jn2 = jx * jx + jy * jy;
        const double jn = std::sqrt(jn2);
        const double tau = minus_p_mu_pa * expm1_nonpositive(jn * minus_inv_k);
        const double slide = std::sqrt(slide2);
        const double inv = 1.0 / (slide != 0.0 ? slide : 1.0);
        const double k = slide != 0.0 ? wy * (-tau * wx[i] * inv) : 0.0;
        const double dfy = k * slide_y[i];
        acc_fy[i] += dfy;
        if (kAll) {
          const double dfx = k * slide_x;
          acc_fx[i] += dfx;
          acc_mz[i] += xc[i] * dfy - y * dfx;
        }
      }
    } else {
      for (int i = 0; i < n; ++i) {
        const double slide2 = slide_x2 + slide_y2[i];
        const double slide = std::sqrt(slide2);
        const double inv = 1.0 / (slide != 0.0 ? slide : 1.0);
        const double k = slide != 0.0 ? wy * (-p_mu_pa * wx[i] * inv) : 0.0;
        const double dfy = k * slide_y[i];
        acc_fy[i] += dfy;
        if (kAll) {
          const double dfx = k * slide_x;
          acc_fx[i] += dfx;
          acc_mz[i] += xc[i] * dfy - y * dfx;
        }
      }
    }
  }

  // Pass 3, in node order.
  SideForces out;
  for (int i = 0; i < n; ++i) {
    out.longitudinal_n += acc_fy[i];
    if (kAll) {
      out.lateral_n += acc_fx[i];
      out.yaw_moment_n_m += acc_mz[i];
    }
  }
  return out;
}

// The full-friction plant spends nearly all its time here (4 RK4 stages x 2 sides x 128 nodes per
// step), so the kernel is cloned for AVX-512 and AVX2 and picked at load time. The file is built
// with -ffp-contract=off and no sum runs across lanes, so every clone gives the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#define ROVER_FRICTION_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define ROVER_FRICTION_CLONES
#endif

ROVER_FRICTION_CLONES
SideForces side_dispatch(const KernelArgs& a, double v_m_s, double yaw_rate_rad_s, double omega_rad_s,
                         int side_sign) {
  if (a.nodes == 8) return side_kernel<8, true>(a, v_m_s, yaw_rate_rad_s, omega_rad_s, side_sign);
  return side_kernel<0, true>(a, v_m_s, yaw_rate_rad_s, omega_rad_s, side_sign);
}

ROVER_FRICTION_CLONES
double longitudinal_dispatch(const KernelArgs& a, double v_m_s, double yaw_rate_rad_s, double omega_rad_s,
                             int side_sign) {
  if (a.nodes == 8) return side_kernel<8, false>(a, v_m_s, yaw_rate_rad_s, omega_rad_s, side_sign).longitudinal_n;
  return side_kernel<0, false>(a, v_m_s, yaw_rate_rad_s, omega_rad_s, side_sign).longitudinal_n;
}

}  // namespace

template <typename Args>
void ShearFriction::fill_args(Args* out) const {
  Args& a = *out;
  a.radius_m = _radius_m;
  a.half_track_m = _half_track_m;
  a.p_mu_pa = _p_mu_pa;
  a.inv_shear_modulus = _inv_shear_modulus;
  a.nodes = _nodes;
  a.x_m = _x_m.data();
  a.wx = _wx.data();
  for (int p = 0; p < 2; ++p) {
    a.patches[p] = PatchView{_patches[p].y_lo_m, _patches[p].y_hi_m, _patches[p].y_m.data(), _patches[p].wy.data()};
  }
}

SideForces ShearFriction::side(double v_m_s, double yaw_rate_rad_s, double omega_rad_s, int side_sign) const {
  KernelArgs a;
  fill_args(&a);
  return side_dispatch(a, v_m_s, yaw_rate_rad_s, omega_rad_s, side_sign);
}

void ShearFriction::longitudinal(double omega_left_rad_s, double omega_right_rad_s, double* left_n,
                                 double* right_n) const {
  const double v = 0.5 * _radius_m * (omega_left_rad_s + omega_right_rad_s);
  const double yaw_rate = _radius_m * (omega_right_rad_s - omega_left_rad_s) / _alpha_track_m;
  KernelArgs a;
  fill_args(&a);
  *left_n = longitudinal_dispatch(a, v, yaw_rate, omega_left_rad_s, -1);
  *right_n = longitudinal_dispatch(a, v, yaw_rate, omega_right_rad_s, +1);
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
