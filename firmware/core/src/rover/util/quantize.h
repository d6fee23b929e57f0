// SPDX-License-Identifier: MIT
#pragma once
// Float -> fixed-point integer with rounding and saturation, for wire formats (link) and text logs.
// Converting an out-of-range float to an integer is undefined behaviour in C++, so every path
// clamps in the float domain first. NaN maps to 0 unless the caller handles it before.
#include <math.h>
#include <stdint.h>

#include "rover/util/float_bits.h"
#include "rover/util/scalar.h"

namespace rover {
namespace util {

/// Round half away from zero, saturating to [INT32_MIN, INT32_MAX]; NaN -> 0.
inline int32_t round_to_i32(float x) {
  // The range tests on the bit pattern (|x| orders like its magnitude bits): on the AVR three float
  // comparisons and an add cost ~40 us, these a few integer instructions. lroundf rounds exactly
  // (x + 0.5 would turn 0.49999997 into 1).
  const uint32_t b = float_bits(x);
  const uint32_t magnitude = b & 0x7FFFFFFFu;
  if (magnitude > 0x7F800000u) return 0;  // NaN
  if (magnitude >= 0x4F000000u) return (b & 0x80000000u) != 0 ? INT32_MIN : INT32_MAX;  // |x| >= 2^31
  return static_cast<int32_t>(lroundf(x));
}

/// round(value * scale) saturated to [lo, hi]; NaN -> 0 clamped into [lo, hi].
inline int32_t quantize(float value, float scale, int32_t lo, int32_t hi) {
  return clamp(round_to_i32(value * scale), lo, hi);
}

/// round(value * scale) as int16, saturating; e.g. scale 1000 for m -> mm.
inline int16_t quantize_i16(float value, float scale) {
  return static_cast<int16_t>(quantize(value, scale, INT16_MIN, INT16_MAX));
}
/// round(value * scale) as uint16, saturating at 0 and 65535.
inline uint16_t quantize_u16(float value, float scale) {
  return static_cast<uint16_t>(quantize(value, scale, 0, UINT16_MAX));
}
/// round(value * scale) as uint8, saturating at 0 and 255.
inline uint8_t quantize_u8(float value, float scale) {
  return static_cast<uint8_t>(quantize(value, scale, 0, UINT8_MAX));
}

}  // namespace util
}  // namespace rover
