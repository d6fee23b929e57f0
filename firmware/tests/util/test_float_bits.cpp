// SPDX-License-Identifier: MIT
#include "rover/util/float_bits.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

#include "rover/util/scalar.h"

using rover::util::is_finite;
using rover::util::is_finite_bits;

TEST(FloatBits, AgreesWithIsFiniteOnSpecialValues) {
  const float inf = std::numeric_limits<float>::infinity();
  const float values[] = {0.0f,    -0.0f,   1.0f,     -1.0f,  FLT_MIN, -FLT_MIN, FLT_MAX, -FLT_MAX,
                          1e-45f,  -1e-45f, 3.14159f, 1e30f,  inf,     -inf,     std::numeric_limits<float>::quiet_NaN(),
                          -std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::signaling_NaN()};
  for (float v : values) EXPECT_EQ(is_finite_bits(v), is_finite(v)) << v;
}

TEST(FloatBits, AgreesWithIsFiniteOnEveryExponent) {
  // One mantissa pattern per exponent and sign: the test only looks at the exponent bits.
  for (uint32_t sign = 0; sign < 2; ++sign) {
    for (uint32_t e = 0; e < 256; ++e) {
      for (uint32_t m : {0u, 1u, 0x400000u, 0x7FFFFFu}) {
        const uint32_t bits = (sign << 31) | (e << 23) | m;
        float v;
        std::memcpy(&v, &bits, sizeof v);
        EXPECT_EQ(is_finite_bits(v), std::isfinite(v)) << std::hex << bits;
      }
    }
  }
}

TEST(FloatBits, OrderKeyOrdersLikeTheFloats) {
  const float inf = std::numeric_limits<float>::infinity();
  // Ascending, with -0 before +0 (equal as floats, adjacent keys).
  const float ascending[] = {-inf, -FLT_MAX, -1e10f, -1.0f, -FLT_MIN, -1e-45f, -0.0f,   0.0f,
                             1e-45f, FLT_MIN,  0.5f,   1.0f,  1.0000001f, 255.0f, FLT_MAX, inf};
  const size_t n = sizeof ascending / sizeof ascending[0];
  for (size_t i = 0; i + 1 < n; ++i) {
    EXPECT_LT(rover::util::float_order_key(ascending[i]), rover::util::float_order_key(ascending[i + 1]))
        << ascending[i] << " vs " << ascending[i + 1];
  }
  // Every pair of a pseudo-random sample: key order == float order.
  uint32_t state = 12345u;
  float sample[200];
  for (float& v : sample) {
    state = state * 1664525u + 1013904223u;
    const uint32_t bits = state & 0xFF7FFFFFu;  // exponent never all ones: no NaN or inf
    std::memcpy(&v, &bits, sizeof v);
  }
  for (float a : sample) {
    for (float b : sample) {
      if (a == b) continue;
      EXPECT_EQ(a < b, rover::util::float_order_key(a) < rover::util::float_order_key(b)) << a << " " << b;
    }
  }
}
