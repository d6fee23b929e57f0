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
  // Most angles are already in range (a comparison each); the rest are reduced arithmetically. Not
  // atan2f(sinf, cosf): that costs three transcendental calls, about 0.5 ms on the AVR.
  if (a_rad > kPi || a_rad <= -kPi) {
    if (!(a_rad == a_rad) || a_rad > 1e30f || a_rad < -1e30f) return a_rad - a_rad;  // NaN, inf -> NaN
    // Whole turns removed with 2pi split in two (Cody-Waite): 6.28125 has 8 significant bits, so
    // k * 6.28125f is exact for |k| < 2^16 and the float error of 2pi does not grow with k.
    const float k = floorf((a_rad + kPi) * (1.0f / kTwoPi));
    a_rad = (a_rad - k * 6.28125f) - k * 1.93530717958647692e-3f;
    if (a_rad <= -kPi) a_rad += kTwoPi;
    if (a_rad > kPi) a_rad -= kTwoPi;
  }
  return a_rad;
}

/// Shortest signed difference a - b, wrapped to (-pi, pi].
inline float angle_diff_rad(float a_rad, float b_rad) { return wrap_angle_rad(a_rad - b_rad); }

constexpr float deg_to_rad(float deg) { return deg * kRadPerDeg; }
constexpr float rad_to_deg(float rad) { return rad * kDegPerRad; }

}  // namespace math
}  // namespace rover
