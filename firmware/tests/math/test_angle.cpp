// SPDX-License-Identifier: MIT
#include "rover/math/angle.h"

#include <gtest/gtest.h>

#include <cmath>

using rover::math::angle_diff_rad;
using rover::math::deg_to_rad;
using rover::math::kPi;
using rover::math::kTwoPi;
using rover::math::rad_to_deg;
using rover::math::wrap_angle_rad;

namespace {

// Angular distance on the circle computed in double, insensitive to which side of +-pi a value sits.
double circle_distance(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * M_PI);
  return std::fabs(d);
}

// Sweep of inputs: many turns either way, including exact multiples of pi and values next to them.
template <typename F>
void for_each_angle(F f) {
  for (int i = -4000; i <= 4000; ++i) f(static_cast<float>(i) * 0.0125f);  // [-50, 50] rad
  for (int k = -20; k <= 20; ++k) {
    const float m = static_cast<float>(k) * kPi;
    f(m);
    f(std::nextafter(m, 1e9f));
    f(std::nextafter(m, -1e9f));
  }
}

}  // namespace

TEST(Angle, WrapRangeIsMinusPiExclusivePiInclusive) {
  for_each_angle([](float a) {
    const float w = wrap_angle_rad(a);
    EXPECT_GT(w, -kPi) << "a = " << a;
    EXPECT_LE(w, kPi) << "a = " << a;
  });
}

TEST(Angle, WrapPreservesTheDirection) {
  for_each_angle([](float a) {
    const float w = wrap_angle_rad(a);
    EXPECT_LT(circle_distance(static_cast<double>(w), static_cast<double>(a)), 2e-6) << "a = " << a;
  });
}

TEST(Angle, WrapIsIdentityInsideTheRange) {
  for (int i = -999; i <= 1000; ++i) {
    const float a = static_cast<float>(i) * (3.14f / 1000.0f);
    EXPECT_NEAR(wrap_angle_rad(a), a, 1e-6f) << "a = " << a;
  }
}

TEST(Angle, WrapIsIdempotent) {
  for_each_angle([](float a) {
    const float w = wrap_angle_rad(a);
    const float ww = wrap_angle_rad(w);
    EXPECT_LT(circle_distance(static_cast<double>(ww), static_cast<double>(w)), 1e-6) << "a = " << a;
    EXPECT_GT(ww, -kPi);
    EXPECT_LE(ww, kPi);
  });
}

TEST(Angle, MinusPiMapsToPlusPi) {
  // The half-open interval: -pi itself (atan2 of (-0, -1)) must come out as +pi.
  EXPECT_FLOAT_EQ(wrap_angle_rad(-kPi), kPi);
  EXPECT_NEAR(std::fabs(wrap_angle_rad(kPi)), kPi, 1e-6f);
  EXPECT_NEAR(std::fabs(wrap_angle_rad(3.0f * kPi)), kPi, 2e-6f);
  EXPECT_FLOAT_EQ(wrap_angle_rad(0.0f), 0.0f);
  EXPECT_NEAR(wrap_angle_rad(kTwoPi), 0.0f, 1e-6f);
}

TEST(Angle, DifferenceIsShortestSignedArc) {
  // Across the +-pi seam: from just below +pi to just above -pi is a small positive (CCW) step.
  EXPECT_NEAR(angle_diff_rad(-kPi + 0.1f, kPi - 0.1f), 0.2f, 1e-5f);
  EXPECT_NEAR(angle_diff_rad(kPi - 0.1f, -kPi + 0.1f), -0.2f, 1e-5f);
  EXPECT_NEAR(angle_diff_rad(0.3f, -0.2f), 0.5f, 1e-6f);
  EXPECT_NEAR(angle_diff_rad(deg_to_rad(350.0f), deg_to_rad(10.0f)), deg_to_rad(-20.0f), 1e-5f);
}

TEST(Angle, DifferenceIsAntisymmetricAndBounded) {
  for (int i = -60; i <= 60; ++i) {
    for (int j = -60; j <= 60; j += 7) {
      const float a = static_cast<float>(i) * 0.11f;
      const float b = static_cast<float>(j) * 0.13f;
      const float d = angle_diff_rad(a, b);
      EXPECT_GT(d, -kPi);
      EXPECT_LE(d, kPi);
      // a = b + d on the circle.
      EXPECT_LT(circle_distance(static_cast<double>(b + d), static_cast<double>(a)), 5e-6);
      const float r = angle_diff_rad(b, a);
      if (std::fabs(d) < kPi - 1e-4f) {
        EXPECT_NEAR(r, -d, 1e-5f) << a << " " << b;
      }
    }
  }
}

TEST(Angle, DegreeRadianRoundTrip) {
  EXPECT_NEAR(deg_to_rad(180.0f), kPi, 1e-6f);
  EXPECT_NEAR(rad_to_deg(kPi / 2.0f), 90.0f, 1e-4f);
  for (int d = -720; d <= 720; d += 15) {
    const float deg = static_cast<float>(d);
    EXPECT_NEAR(rad_to_deg(deg_to_rad(deg)), deg, 1e-3f);
  }
}
