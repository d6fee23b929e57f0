// SPDX-License-Identifier: MIT
#pragma once
// Angles: radians, CCW positive from +x (East), wrapped to (-pi, pi] (MODEL.md section 1).
#include <math.h>

namespace rover {
namespace math {

constexpr float kPi = 3.14159265358979f;
constexpr float kTwoPi = 6.28318530717959f;
constexpr float kDegPerRad = 57.2957795130823f;
constexpr float kRadPerDeg = 0.0174532925199433f;

/// Wrap to (-pi, pi].
inline float wrap_angle_rad(float a_rad) {
  float w = atan2f(sinf(a_rad), cosf(a_rad));
  // atan2 returns [-pi, pi]; map -pi to +pi so the interval is half-open as documented.
  if (w <= -kPi) w += kTwoPi;
  return w;
}

/// Shortest signed difference a - b, wrapped to (-pi, pi].
inline float angle_diff_rad(float a_rad, float b_rad) { return wrap_angle_rad(a_rad - b_rad); }

constexpr float deg_to_rad(float deg) { return deg * kRadPerDeg; }
constexpr float rad_to_deg(float rad) { return rad * kDegPerRad; }

}  // namespace math
}  // namespace rover
