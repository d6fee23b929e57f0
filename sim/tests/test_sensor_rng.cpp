// SPDX-License-Identifier: MIT
#include "sim/util/rng.h"

#include <gtest/gtest.h>

#include <cmath>

using rover::sim::Rng;

TEST(SensorRng, Splitmix64ReferenceValue) {
  uint64_t state = 0;
  EXPECT_EQ(rover::sim::splitmix64(&state), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(state, 0x9E3779B97F4A7C15ull);
}

TEST(SensorRng, Xoshiro256StarStarReferenceSequence) {
  // Reference implementation (prng.di.unimi.it) from the state {1, 2, 3, 4}.
  Rng r;
  r.set_state(1, 2, 3, 4);
  EXPECT_EQ(r.next_u64(), 11520ull);
  EXPECT_EQ(r.next_u64(), 0ull);
  EXPECT_EQ(r.next_u64(), 1509978240ull);
  EXPECT_EQ(r.next_u64(), 1215971899390074240ull);
}

TEST(SensorRng, SameSeedSameSequenceOtherSeedOther) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    ASSERT_EQ(x, y);
    differs = differs || x != z;
  }
  EXPECT_TRUE(differs);
  a.reseed(7);
  b.reseed(7);
  EXPECT_EQ(a.split().next_u64(), b.split().next_u64());
}

TEST(SensorRng, UniformAndNormalMoments) {
  Rng r(1);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.003);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12.0, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  // Tolerances ~5 sigma of the sample moments (sd sqrt(2/n) and sqrt(96/n)).
  EXPECT_NEAR(sn2 / n, 1.0, 0.016);
  EXPECT_NEAR(sn4 / n, 3.0, 0.11);
  int hits = 0;
  for (int i = 0; i < n; ++i) hits += r.bernoulli(0.25) ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(hits) / n, 0.25, 0.005);
  EXPECT_FALSE(r.bernoulli(0.0));
  for (int i = 0; i < 1000; ++i) ASSERT_LT(r.below(7), 7u);
}
