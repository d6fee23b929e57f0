// SPDX-License-Identifier: MIT
#pragma once
// Float classification from the bit pattern (IEEE 754 binary32 on both the AVR and the host).
// avr-libc's isnan/isinf are library calls doing float comparisons, about 10 us per
// util::is_finite at 16 MHz; the exponent test is a handful of integer instructions. Used in the
// motor board's control step (guidance, observer, cascade), which calls it ~40 times per step.
#include <stdint.h>
#include <string.h>

namespace rover {
namespace util {

static_assert(sizeof(float) == 4, "binary32 float expected");

/// The bit pattern of x.
inline uint32_t float_bits(float x) {
  uint32_t b;
  memcpy(&b, &x, sizeof b);
  return b;
}

/// An integer that orders like x for every non-NaN float (-0 just below +0): compares of these
/// are a few instructions on the AVR, a float comparison is a library call.
inline uint32_t float_order_key(float x) {
  const uint32_t b = float_bits(x);
  return (b & 0x80000000u) != 0 ? ~b : (b | 0x80000000u);
}

/// True unless x is NaN or infinite (exponent bits all ones): the same answer as is_finite().
inline bool is_finite_bits(float x) { return (float_bits(x) & 0x7F800000u) != 0x7F800000u; }

}  // namespace util
}  // namespace rover
