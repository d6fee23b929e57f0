// SPDX-License-Identifier: MIT
// The vectorised shear-stress kernel (shear_friction.cpp) against the plain quadrature it replaced:
// same nodes, same formulas, only the evaluation order, the series for expm1/sin/cos and the
// per-node accumulation differ, so the forces must agree to rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "sim/plant/plant_params.h"
#include "sim/plant/shear_friction.h"

using rover::sim::gauss_legendre;
using rover::sim::PlantParams;
using rover::sim::ShearFriction;
using rover::sim::SideForces;

namespace {

// The straightforward implementation (row by row, std::expm1, std::sin/cos of theta).
SideForces reference_side(const PlantParams& params, int nodes, double v_m_s, double yaw_rate_rad_s,
                          double omega_rad_s, int side_sign) {
  std::vector<double> t(static_cast<std::size_t>(nodes)), w(static_cast<std::size_t>(nodes));
  gauss_legendre(nodes, t.data(), w.data());
  const double half_b = 0.5 * params.patch_width_m;
  const double outer = 0.5 * params.patch_span_m, inner = 0.5 * params.patch_gap_m;
  const double bounds[2][2] = {{inner, outer}, {-outer, -inner}};
  const double p_mu = params.contact_pressure_pa() * params.friction_coeff;
  const double tread = params.wheel_radius_m * omega_rad_s;
  const double line = side_sign * 0.5 * params.track_m;
  const bool rolling = tread != 0.0;
  SideForces out;
  for (const auto& b : bounds) {
    const double mid = 0.5 * (b[0] + b[1]), half_len = 0.5 * (b[1] - b[0]);
    const double entry = tread >= 0.0 ? b[1] : b[0];
    for (int j = 0; j < nodes; ++j) {
      const double y = mid + half_len * t[static_cast<std::size_t>(j)];
      const double wy = half_len * w[static_cast<std::size_t>(j)];
      double ax = 0.0, bx = 0.0, ay = 0.0, by = 0.0;
      if (rolling) {
        const double tt = (entry - y) / tread;
        const double theta = yaw_rate_rad_s * tt, half = 0.5 * theta;
        const double s_half = std::sin(half), sin_t = std::sin(theta), cos_t = std::cos(theta);
        const double half_sinc2 = std::fabs(half) > 1e-8 ? s_half * s_half / half : half;
        const double sinc_t = std::fabs(theta) > 1e-8 ? sin_t / theta : 1.0 - theta * theta / 6.0;
        ax = -2.0 * s_half * s_half;
        bx = -v_m_s * tt * half_sinc2 - y * sin_t;
        ay = sin_t;
        by = v_m_s * tt * sinc_t + y * cos_t - entry;
      }
      const double slide_x = -yaw_rate_rad_s * y;
      for (int i = 0; i < nodes; ++i) {
        const double xc = line + half_b * t[static_cast<std::size_t>(i)];
        const double wx = half_b * w[static_cast<std::size_t>(i)];
        const double slide_y = v_m_s + yaw_rate_rad_s * xc - tread;
        const double slide = std::sqrt(slide_x * slide_x + slide_y * slide_y);
        if (slide == 0.0) continue;
        double tau = p_mu;
        if (rolling) {
          const double jx = ax * xc + bx, jy = ay * xc + by;
          tau = -p_mu * std::expm1(-std::sqrt(jx * jx + jy * jy) / params.shear_modulus_m);
        }
        const double k = -tau * wx * wy / slide;
        out.longitudinal_n += k * slide_y;
        out.lateral_n += k * slide_x;
        out.yaw_moment_n_m += xc * k * slide_y - y * k * slide_x;
      }
    }
  }
  return out;
}

struct Case {
  double v, yaw_rate, omega;
};

std::vector<Case> cases() {
  const PlantParams p;
  const double r = p.wheel_radius_m;
  std::vector<Case> c = {
      {0.5, 0.0, 0.5 / r},         // rolling without slip: exactly zero
      {0.5, 0.0, 0.525 / r},       // straight with slip
      {0.6, 0.3, 0.63 / r},        // gentle turn
      {0.0, 2.0, 0.13 / r},        // pivot
      {0.0, 9.0, 0.02 / r},        // fast pivot on a slow tread: half angles beyond pi/4
      {-0.4, -0.5, -0.45 / r},     // reversing
      {0.3, 0.1, 0.0},             // stopped wheel, body moving
      {0.0, 0.0, 0.0},             // at rest
      {1e-9, 1e-9, 3e-8 / r},      // tiny motion (series branches of sinc)
  };
  // A sweep of directions and magnitudes.
  for (int k = 0; k < 48; ++k) {
    const double a = 2.0 * 3.14159265358979323846 * k / 48.0;
    const double wl = 20.0 * std::cos(a), wr = 20.0 * std::sin(a);
    const double v = 0.5 * r * (wl + wr), yr = r * (wr - wl) / (p.alpha * p.track_m);
    c.push_back({v, yr, wl});
    c.push_back({v, yr, 0.3 * wr});
  }
  return c;
}

}  // namespace

TEST(ShearFrictionKernel, MatchesThePlainQuadratureToRounding) {
  const PlantParams p;
  for (int nodes : {8, 5, 12}) {  // the compile-time 8-node kernel and the general one
    const ShearFriction f(p, nodes);
    for (const Case& c : cases()) {
      for (int side : {-1, +1}) {
        const SideForces a = f.side(c.v, c.yaw_rate, c.omega, side);
        const SideForces b = reference_side(p, nodes, c.v, c.yaw_rate, c.omega, side);
        const double scale = std::fabs(b.longitudinal_n) + std::fabs(b.lateral_n) + 1e-12;
        EXPECT_NEAR(a.longitudinal_n, b.longitudinal_n, 1e-12 * scale)
            << "nodes " << nodes << " v " << c.v << " r " << c.yaw_rate << " w " << c.omega;
        EXPECT_NEAR(a.lateral_n, b.lateral_n, 1e-12 * scale);
        EXPECT_NEAR(a.yaw_moment_n_m, b.yaw_moment_n_m, 1e-12 * scale);
      }
    }
  }
}

TEST(ShearFrictionKernel, RollingWithoutSlipIsExactlyZero) {
  const PlantParams p;
  const ShearFriction f(p);
  const SideForces s = f.side(0.5, 0.0, 0.5 / p.wheel_radius_m, -1);
  EXPECT_EQ(s.longitudinal_n, 0.0);
  EXPECT_EQ(s.lateral_n, 0.0);
}

TEST(ShearFrictionKernel, LongitudinalOnlyGivesTheSameBits) {
  const PlantParams p;
  const ShearFriction f(p);
  for (const Case& c : cases()) {
    const double wl = c.omega, wr = c.omega * 0.7 + 1.0;
    const auto both = f.evaluate(wl, wr);
    double fl = 0.0, fr = 0.0;
    f.longitudinal(wl, wr, &fl, &fr);
    EXPECT_EQ(std::memcmp(&fl, &both.left.longitudinal_n, sizeof fl), 0);
    EXPECT_EQ(std::memcmp(&fr, &both.right.longitudinal_n, sizeof fr), 0);
  }
}

TEST(ShearFrictionKernel, NonFiniteInputPropagates) {
  const ShearFriction f{PlantParams()};
  EXPECT_TRUE(std::isnan(f.side(std::nan(""), 0.0, 10.0, 1).longitudinal_n));
}
