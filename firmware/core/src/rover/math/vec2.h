// SPDX-License-Identifier: MIT
#pragma once
// 2-D vector in metres (or any unit); world frame ENU unless the name says otherwise.
#include <math.h>

namespace rover {
namespace math {

struct Vec2 {
  float x{0.0f};
  float y{0.0f};

  constexpr Vec2() = default;
  constexpr Vec2(float x_, float y_) : x(x_), y(y_) {}

  constexpr Vec2 operator+(Vec2 o) const { return Vec2(x + o.x, y + o.y); }
  constexpr Vec2 operator-(Vec2 o) const { return Vec2(x - o.x, y - o.y); }
  constexpr Vec2 operator-() const { return Vec2(-x, -y); }
  constexpr Vec2 operator*(float k) const { return Vec2(x * k, y * k); }
  constexpr Vec2 operator/(float k) const { return Vec2(x / k, y / k); }
  Vec2& operator+=(Vec2 o) { x += o.x; y += o.y; return *this; }
  Vec2& operator-=(Vec2 o) { x -= o.x; y -= o.y; return *this; }

  constexpr float dot(Vec2 o) const { return x * o.x + y * o.y; }
  constexpr float cross(Vec2 o) const { return x * o.y - y * o.x; }
  float norm() const { return sqrtf(x * x + y * y); }
  constexpr float norm_sq() const { return x * x + y * y; }
  /// Angle from +x, CCW, in (-pi, pi].
  float angle_rad() const { return atan2f(y, x); }
  /// Rotated CCW by a_rad.
  Vec2 rotated(float a_rad) const { return rotated(cosf(a_rad), sinf(a_rad)); }
  /// Rotated CCW by the angle whose cosine and sine are given (no trigonometry).
  constexpr Vec2 rotated(float cos_a, float sin_a) const { return Vec2(cos_a * x - sin_a * y, sin_a * x + cos_a * y); }
  static Vec2 from_polar(float r, float a_rad) { return Vec2(r * cosf(a_rad), r * sinf(a_rad)); }
};

inline Vec2 operator*(float k, Vec2 v) { return v * k; }

}  // namespace math
}  // namespace rover
