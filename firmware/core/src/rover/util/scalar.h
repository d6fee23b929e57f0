// SPDX-License-Identifier: MIT
#pragma once
// Small scalar helpers: the core may not include <algorithm> or <cmath> (avr-libc has no C++ library).
#include <math.h>
#include <stdint.h>

namespace rover {
namespace util {

template <typename T>
constexpr T min_of(T a, T b) { return b < a ? b : a; }

template <typename T>
constexpr T max_of(T a, T b) { return a < b ? b : a; }

/// Clamp x to [lo, hi]; requires lo <= hi.
template <typename T>
constexpr T clamp(T x, T lo, T hi) { return x < lo ? lo : (hi < x ? hi : x); }

template <typename T>
constexpr T square(T x) { return x * x; }

template <typename T>
constexpr T abs_of(T x) { return x < T(0) ? -x : x; }

/// -1, 0 or +1.
inline float sign_of(float x) { return x > 0.0f ? 1.0f : (x < 0.0f ? -1.0f : 0.0f); }

/// True unless x is NaN or infinite (isfinite is a macro in avr-libc and a function in glibc).
inline bool is_finite(float x) { return !isnan(x) && !isinf(x); }

}  // namespace util
}  // namespace rover
