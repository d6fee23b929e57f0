// SPDX-License-Identifier: MIT
// MODEL.md 7.4 closed forms and properties of the shear-force quadrature.
#include "sim/plant/shear_friction.h"

#include <gtest/gtest.h>

#include <cmath>

using rover::sim::ContactForces;
using rover::sim::PlantParams;
using rover::sim::ShearFriction;
using rover::sim::SideForces;

namespace {
const PlantParams kSeed{};
double saturated_bound_n() {
  return 2.0 * kSeed.contact_pressure_pa() * kSeed.friction_coeff * kSeed.patch_width_m * kSeed.patch_length_m();
}
}  // namespace

TEST(ShearFriction, StraightWithoutSlipIsExactlyZero) {
  const ShearFriction friction(kSeed);
  for (double speed : {-0.8, -0.1, 0.05, 0.5, 1.0}) {
    const ContactForces f = friction.evaluate(speed / kSeed.wheel_radius_m, speed / kSeed.wheel_radius_m);
    EXPECT_EQ(f.left.longitudinal_n, 0.0);
    EXPECT_EQ(f.right.longitudinal_n, 0.0);
    EXPECT_EQ(f.left.lateral_n, 0.0);
    EXPECT_EQ(f.yaw_moment_n_m(), 0.0);
  }
}

TEST(ShearFriction, StraightWithSlipMatchesClosedForm) {
  const ShearFriction friction(kSeed);
  const double p_mu = kSeed.contact_pressure_pa() * kSeed.friction_coeff;
  const double b = kSeed.patch_width_m, l = kSeed.patch_length_m(), k = kSeed.shear_modulus_m;
  for (double tread : {0.3, 0.525, 0.7, 0.45}) {
    const double v = 0.5, slip = v - tread;
    const double lambda = k * tread / std::fabs(slip);
    const double expected = -std::copysign(1.0, slip) * 2.0 * p_mu * b * (l - lambda * (1.0 - std::exp(-l / lambda)));
    const SideForces f = friction.side(v, 0.0, tread / kSeed.wheel_radius_m, -1);
    EXPECT_NEAR(f.longitudinal_n, expected, 1e-9 * std::fabs(expected)) << "tread " << tread;
  }
  // The worked example of MODEL.md: v = 0.5, r omega = 0.525 gives F = +0.2344 N.
  EXPECT_NEAR(friction.side(0.5, 0.0, 0.525 / kSeed.wheel_radius_m, +1).longitudinal_n, 0.2344, 5e-5);
}

TEST(ShearFriction, ForceNeverExceedsSaturatedBound) {
  const ShearFriction friction(kSeed);
  const double bound = saturated_bound_n();
  EXPECT_NEAR(bound, 1.225, 5e-4);
  for (double wl = -30.0; wl <= 30.0; wl += 2.5) {
    for (double wr = -30.0; wr <= 30.0; wr += 2.5) {
      const ContactForces f = friction.evaluate(wl, wr);
      EXPECT_LE(std::fabs(f.left.longitudinal_n), bound * (1.0 + 1e-12));
      EXPECT_LE(std::fabs(f.right.longitudinal_n), bound * (1.0 + 1e-12));
    }
  }
}

TEST(ShearFriction, MirrorSymmetrySwapsSides) {
  const ShearFriction friction(kSeed);
  const double pairs[][2] = {{20.85, 26.78}, {2.9, 17.6}, {-10.0, 10.0}, {-5.0, 15.0}, {-20.0, -8.0}, {0.0, 12.0}};
  for (const auto& pr : pairs) {
    const ContactForces a = friction.evaluate(pr[0], pr[1]);
    const ContactForces b = friction.evaluate(pr[1], pr[0]);
    EXPECT_NEAR(a.left.longitudinal_n, b.right.longitudinal_n, 1e-10);
    EXPECT_NEAR(a.right.longitudinal_n, b.left.longitudinal_n, 1e-10);
    EXPECT_NEAR(a.yaw_moment_n_m(), -b.yaw_moment_n_m(), 1e-10);
  }
}

TEST(ShearFriction, EightNodesWithinOneMillionthOfAFineRule) {
  const ShearFriction coarse(kSeed, 8), fine(kSeed, 32);
  // Includes the tight turn of MODEL.md 7.4 (0.10 / 0.60 m/s, R = 0.17 m), a pivot and reversing.
  const double speeds_m_s[][2] = {{0.709, 0.911}, {0.638, 0.969}, {0.10, 0.60}, {-0.3, 0.3}, {-0.5, -0.2}};
  for (const auto& s : speeds_m_s) {
    const ContactForces a = coarse.evaluate(s[0] / kSeed.wheel_radius_m, s[1] / kSeed.wheel_radius_m);
    const ContactForces b = fine.evaluate(s[0] / kSeed.wheel_radius_m, s[1] / kSeed.wheel_radius_m);
    EXPECT_NEAR(a.left.longitudinal_n, b.left.longitudinal_n, 1e-6 * std::fabs(b.left.longitudinal_n) + 1e-12);
    EXPECT_NEAR(a.right.longitudinal_n, b.right.longitudinal_n, 1e-6 * std::fabs(b.right.longitudinal_n) + 1e-12);
  }
}

TEST(ShearFriction, HomogeneousOfDegreeZeroInWheelSpeeds) {
  // The property the friction table relies on.
  const ShearFriction friction(kSeed);
  const ContactForces a = friction.evaluate(3.0, 7.0);
  for (double scale : {0.01, 0.5, 4.0, 13.0}) {
    const ContactForces b = friction.evaluate(3.0 * scale, 7.0 * scale);
    EXPECT_NEAR(a.left.longitudinal_n, b.left.longitudinal_n, 1e-12);
    EXPECT_NEAR(a.right.longitudinal_n, b.right.longitudinal_n, 1e-12);
  }
}

TEST(ShearFriction, SeedSteadyTurnAndPivotForces) {
  const ShearFriction friction(kSeed);
  const double r = kSeed.wheel_radius_m;
  // MODEL.md section 9: the 80/150 steady state with friction: F_l/F_r = -0.290/+0.239 N.
  const ContactForces turn = friction.evaluate(0.7091 / r, 0.9106 / r);
  EXPECT_NEAR(turn.left.longitudinal_n, -0.290, 0.0015);
  EXPECT_NEAR(turn.right.longitudinal_n, 0.239, 0.0015);
  // Pivot at 1 rad/s with alpha = 1.9: F_l/F_r = -0.718/+0.718 N.
  const double w = kSeed.alpha * kSeed.track_m * 1.0 / (2.0 * r);
  const ContactForces pivot = friction.evaluate(-w, w);
  EXPECT_NEAR(pivot.left.longitudinal_n, -0.718, 0.0015);
  EXPECT_NEAR(pivot.right.longitudinal_n, 0.718, 0.0015);
}

TEST(ShearFriction, YawBalanceAlphaIsNearPointContactLimit) {
  // In a steady turn the shear yaw moment vanishes at alpha* = 1.851..1.852 (MODEL.md 7.4).
  const ShearFriction friction(kSeed);
  const double r = kSeed.wheel_radius_m, b = kSeed.track_m;
  for (double radius : {0.0, 0.3, 1.0}) {
    const double yaw_rate = 1.0, v = radius * yaw_rate;
    auto moment = [&](double alpha) {
      const double wl = (v - alpha * b * yaw_rate / 2.0) / r, wr = (v + alpha * b * yaw_rate / 2.0) / r;
      return friction.side(v, yaw_rate, wl, -1).yaw_moment_n_m + friction.side(v, yaw_rate, wr, +1).yaw_moment_n_m;
    };
    double lo = 1.0, hi = 6.0;
    ASSERT_LT(moment(lo) * moment(hi), 0.0);
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (moment(lo) * moment(mid) <= 0.0 ? hi : lo) = mid;
    }
    EXPECT_NEAR(0.5 * (lo + hi), 1.8515, 0.002) << "R = " << radius;
  }
}

TEST(ShearFriction, ReversingIsPhysical) {
  // SEED_ERRATA #6: at v = -0.3 m/s, yaw rate 0.5 rad/s the correct forces are -0.332/+0.435 N.
  const ShearFriction friction(kSeed);
  const double r = kSeed.wheel_radius_m, ab = kSeed.alpha * kSeed.track_m;
  const double v = -0.3, yaw_rate = 0.5;
  const double wl = (v - ab * yaw_rate / 2.0) / r, wr = (v + ab * yaw_rate / 2.0) / r;
  EXPECT_NEAR(friction.side(v, yaw_rate, wl, -1).longitudinal_n, -0.332, 0.002);
  EXPECT_NEAR(friction.side(v, yaw_rate, wr, +1).longitudinal_n, 0.435, 0.002);
}

TEST(GaussLegendre, IntegratesPolynomialsExactly) {
  double x[8], w[8];
  rover::sim::gauss_legendre(8, x, w);
  for (int degree = 0; degree <= 15; ++degree) {
    double sum = 0.0;
    for (int i = 0; i < 8; ++i) sum += w[i] * std::pow(x[i], degree);
    const double exact = degree % 2 ? 0.0 : 2.0 / (degree + 1);
    EXPECT_NEAR(sum, exact, 1e-14) << "degree " << degree;
  }
}
