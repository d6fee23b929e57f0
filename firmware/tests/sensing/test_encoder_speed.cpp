// SPDX-License-Identifier: MIT
#include "rover/sensing/encoder_speed.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

using rover::sensing::distance_per_edge_m;
using rover::sensing::EncoderEdgeQueue;
using rover::sensing::EncoderSpeed;
using rover::sensing::EncoderSpeedParams;
using rover::sensing::EncoderSpeedVariant;

namespace {

constexpr uint32_t kTickUs = 20000;  // control period

// 2 pi 0.034 / 40, the seed's 0.534 cm per edge.
constexpr double kEdgeM = 2.0 * 3.14159265358979323846 * 0.034 / 40.0;

EncoderSpeedParams seed_params() {
  EncoderSpeedParams p;
  p.variant = EncoderSpeedVariant::kSeed;
  return p;
}

// Feeds edge times (microseconds, may wrap) into `enc` tick by tick, as the sensor board does:
// at each tick every edge up to `now` is added, then update(now). Returns the speed after each tick.
struct Driver {
  EncoderSpeed* enc;
  std::vector<uint32_t> edges;
  size_t next{0};

  double tick(uint32_t now_us) {
    while (next < edges.size() && static_cast<int32_t>(edges[next] - now_us) <= 0) {
      enc->add_edge(edges[next]);
      ++next;
    }
    return enc->update(now_us);
  }
};

std::vector<uint32_t> periodic_edges(uint32_t t0_us, double period_us, int n) {
  std::vector<uint32_t> out;
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(t0_us) + std::round(k * period_us);
    out.push_back(static_cast<uint32_t>(static_cast<uint64_t>(t) & 0xFFFFFFFFu));
  }
  return out;
}

}  // namespace

TEST(EncoderSpeed, DistancePerEdgeIsTheSeeds0534Cm) {
  EXPECT_NEAR(distance_per_edge_m(EncoderSpeedParams()), kEdgeM, 1e-9);
  EXPECT_NEAR(distance_per_edge_m(EncoderSpeedParams()), 0.00534, 0.00001);
  EncoderSpeedParams rising;
  rising.edges_per_slot = 1;
  EXPECT_NEAR(distance_per_edge_m(rising), 2.0 * kEdgeM, 1e-9);
  EncoderSpeedParams broken;
  broken.slots = 0;
  EXPECT_EQ(distance_per_edge_m(broken), 0.0f);
}

TEST(EncoderSpeed, PeriodVariantExactAtConstantSpeed) {
  EncoderSpeed enc;
  Driver d{&enc, periodic_edges(1000, 10000.0, 200)};
  const double truth = kEdgeM / 0.010;  // 0.534 m/s
  for (uint32_t now = kTickUs; now < 1900000; now += kTickUs) {
    const double v = d.tick(now);
    if (now >= 3 * kTickUs) {
      ASSERT_NEAR(v, truth, 1e-5 * truth) << "at " << now;
    }
  }
}

TEST(EncoderSpeed, PeriodVariantAtNonIntegerPeriod) {
  // 0.37 m/s: 14434.3 us per edge, stamped to the microsecond.
  const double truth = 0.37;
  EncoderSpeed enc;
  Driver d{&enc, periodic_edges(500, kEdgeM / truth * 1e6, 120)};
  for (uint32_t now = kTickUs; now < 1700000; now += kTickUs) {
    const double v = d.tick(now);
    if (now >= 4 * kTickUs) {
      ASSERT_NEAR(v, truth, 2e-4 * truth) << "at " << now;
    }
  }
}

TEST(EncoderSpeed, SeedVariantExactWhenEdgesDivideTheWindow) {
  EncoderSpeed enc(seed_params());
  Driver d{&enc, periodic_edges(5000, 10000.0, 400)};
  const double truth = kEdgeM / 0.010;
  // The window opens at the first update (t = 20 ms): the first value comes at 520 ms.
  for (uint32_t now = kTickUs; now <= 3 * 500000 + kTickUs; now += kTickUs) {
    const double v = d.tick(now);
    if (now < 520000) {
      ASSERT_EQ(v, 0.0f) << "at " << now;
    } else {
      ASSERT_NEAR(v, truth, 1e-5 * truth) << "at " << now;  // 50 edges per 500 ms
    }
  }
}

TEST(EncoderSpeed, SeedVariantIsQuantisedAndHeld) {
  // 7 ms per edge: 71.4 edges per window, so each window counts 71 or 72 edges.
  EncoderSpeed enc(seed_params());
  Driver d{&enc, periodic_edges(3000, 7000.0, 1000)};
  const double truth = kEdgeM / 0.007;
  const double quantum = kEdgeM / 0.5;  // 1.07 cm/s
  double sum = 0.0;
  int windows = 0;
  double previous = 0.0;
  for (uint32_t now = kTickUs; now <= 6500000; now += kTickUs) {
    const double v = d.tick(now);
    if (now < 520000) continue;
    const uint32_t since_open = now - kTickUs;
    if (since_open % 500000 == 0) {
      const double edges = v * 0.5 / kEdgeM;
      EXPECT_NEAR(edges, std::round(edges), 1e-3) << "not a whole count at " << now;
      EXPECT_LE(std::fabs(v - truth), quantum + 1e-6) << "at " << now;
      sum += v;
      ++windows;
    } else {
      EXPECT_EQ(v, previous) << "seed speed must be held between windows, at " << now;
    }
    previous = v;
  }
  ASSERT_GE(windows, 10);
  EXPECT_NEAR(sum / windows, truth, 0.2 * quantum);
}

TEST(EncoderSpeed, DebounceRejectsBounceEdges) {
  EncoderSpeed enc;
  std::vector<uint32_t> edges;
  for (int k = 0; k < 100; ++k) {
    const uint32_t t = 2000u + static_cast<uint32_t>(k) * 10000u;
    edges.push_back(t);
    edges.push_back(t + 150u);  // contact bounce within 1 ms
    edges.push_back(t + 999u);
  }
  Driver d{&enc, edges};
  double v = 0.0;
  for (uint32_t now = kTickUs; now <= 1000000; now += kTickUs) v = d.tick(now);
  EXPECT_EQ(enc.accepted_edges(), 100u);
  EXPECT_EQ(enc.rejected_edges(), 200u);
  EXPECT_EQ(enc.ticks(), 100);
  EXPECT_NEAR(v, kEdgeM / 0.010, 1e-4);
}

TEST(EncoderSpeed, EdgeExactlyOneDebounceLaterIsAccepted) {
  EncoderSpeed enc;
  EXPECT_TRUE(enc.add_edge(10000));
  EXPECT_FALSE(enc.add_edge(10999));
  EXPECT_TRUE(enc.add_edge(11000));
  EXPECT_FALSE(enc.add_edge(10500));  // out of order
  EXPECT_EQ(enc.rejected_edges(), 2u);
  EXPECT_EQ(enc.accepted_edges(), 2u);
}

TEST(EncoderSpeed, DecaysAsOneEdgePerElapsedTimeThenZero) {
  EncoderSpeed enc;
  Driver d{&enc, periodic_edges(1000, 10000.0, 30)};  // last edge at 291 ms
  const uint32_t last_edge = 1000 + 29 * 10000;
  double previous = 1e9;
  bool reached_zero = false;
  for (uint32_t now = kTickUs; now <= 1000000; now += kTickUs) {
    const double v = d.tick(now);
    if (now <= last_edge) continue;
    const double since_s = (now - last_edge) * 1e-6;
    EXPECT_LE(v, previous + 1e-9) << "must not increase after the edges stop, at " << now;
    if (since_s > 0.010) {
      EXPECT_LE(v, kEdgeM / since_s + 1e-6) << "at " << now;
    }
    if (now - last_edge > 300000) {
      EXPECT_EQ(v, 0.0f) << "at " << now;
      reached_zero = true;
    } else {
      EXPECT_GT(v, 0.0f) << "at " << now;
    }
    previous = v;
  }
  EXPECT_TRUE(reached_zero);
}

TEST(EncoderSpeed, FreshWithinTwoControlTicksOfASpeedStep) {
  // 10 ms per edge until 400 ms, then 5 ms per edge.
  std::vector<uint32_t> edges = periodic_edges(0, 10000.0, 41);  // up to 400 ms
  for (int k = 1; k <= 120; ++k) edges.push_back(400000u + static_cast<uint32_t>(k) * 5000u);
  EncoderSpeed enc;
  Driver d{&enc, edges};
  for (uint32_t now = kTickUs; now <= 400000; now += kTickUs) {
    ASSERT_NEAR(d.tick(now), kEdgeM / 0.010, 1e-4) << "at " << now;
  }
  d.tick(420000);
  for (uint32_t now = 440000; now <= 900000; now += kTickUs) {
    ASSERT_NEAR(d.tick(now), kEdgeM / 0.005, 2e-4) << "at " << now;
  }
}

TEST(EncoderSpeed, WholeSlotsCancelDutyAsymmetry) {
  // Slots 6 ms, bars 4 ms: the true mean period is 5 ms; single intervals alternate +-20 %.
  std::vector<uint32_t> edges;
  uint32_t t = 1000;
  for (int k = 0; k < 200; ++k) {
    edges.push_back(t);
    t += (k % 2 == 0) ? 6000u : 4000u;
  }
  const double truth = kEdgeM / 0.005;
  EncoderSpeed whole;
  Driver dw{&whole, edges};
  EncoderSpeedParams p;
  p.whole_slots = false;
  p.window_us = 1;  // a single interval
  EncoderSpeed single(p);
  Driver ds{&single, edges};
  double worst_single = 0.0;
  for (uint32_t now = 2 * kTickUs; now <= 900000; now += 7000) {
    ASSERT_NEAR(dw.tick(now), truth, 1e-4 * truth) << "at " << now;
    worst_single = std::max(worst_single, std::fabs(ds.tick(now) - truth) / truth);
  }
  EXPECT_GT(worst_single, 0.15);  // the asymmetry the default removes
}

TEST(EncoderSpeed, TimestampWrapAt2Pow32) {
  const uint32_t t0 = 0xFFFFFFFFu - 250000u;  // edges run across the wrap
  for (EncoderSpeedVariant variant : {EncoderSpeedVariant::kPeriod, EncoderSpeedVariant::kSeed}) {
    EncoderSpeedParams p;
    p.variant = variant;
    EncoderSpeed enc(p);
    Driver d{&enc, periodic_edges(t0, 10000.0, 150)};
    const double truth = kEdgeM / 0.010;
    int checked = 0;
    for (uint32_t i = 1; i <= 70; ++i) {
      const uint32_t now = t0 + i * kTickUs;  // wraps after i = 12
      const double v = d.tick(now);
      const bool ready = variant == EncoderSpeedVariant::kPeriod ? i >= 3 : i >= 26;
      if (ready) {
        ASSERT_NEAR(v, truth, 1e-4 * truth) << "tick " << i;
        ++checked;
      }
    }
    EXPECT_GT(checked, 40);
    EXPECT_EQ(enc.rejected_edges(), 0u);
  }
}

TEST(EncoderSpeed, DirectionSignAppliesToSpeedAndOdometry) {
  EncoderSpeed enc;
  enc.set_direction(-1);
  Driver d{&enc, periodic_edges(1000, 10000.0, 50)};
  double v = 0.0;
  for (uint32_t now = kTickUs; now <= 300000; now += kTickUs) v = d.tick(now);
  EXPECT_NEAR(v, -kEdgeM / 0.010, 1e-4);
  EXPECT_EQ(enc.ticks(), -30);
  EXPECT_NEAR(enc.distance_m(), -30.0 * kEdgeM, 1e-6);
  enc.set_direction(0);  // released: keeps reverse
  EXPECT_EQ(enc.direction(), -1);
  // Told to go forward while the edges keep coming every 10 ms: the wheel is still rolling
  // backwards, and its edges count backwards until it has stopped.
  enc.set_direction(5);
  EXPECT_EQ(enc.direction(), -1);
  for (uint32_t now = 320000; now <= 500000; now += kTickUs) v = d.tick(now);
  EXPECT_NEAR(v, -kEdgeM / 0.010, 1e-4);
  EXPECT_EQ(enc.ticks(), -50);
  enc.update(520000);  // 29 ms without an edge: stopped, the reversal applies
  EXPECT_EQ(enc.direction(), 1);
  Driver fwd{&enc, periodic_edges(600000, 10000.0, 20)};
  for (uint32_t now = 600000; now <= 800000; now += kTickUs) v = fwd.tick(now);
  EXPECT_NEAR(v, kEdgeM / 0.010, 1e-4);
  EXPECT_EQ(enc.ticks(), -50 + 20);
  EXPECT_NEAR(enc.distance_m(), -30.0 * kEdgeM, 1e-6);
}

TEST(EncoderSpeed, ReversalCountsTheSlowingWheelTheOldWay) {
  // Forward at 10 ms per edge, then reverse commanded: the wheel slows (intervals 12, 15, 19 ms)
  // through zero (a 30 ms interval) and speeds up backwards (18, 12, 10 ms).
  EncoderSpeed enc;
  enc.set_direction(1);
  uint32_t t = 0;
  for (int k = 0; k < 10; ++k) enc.add_edge(t += 10000);
  EXPECT_EQ(enc.ticks(), 10);
  enc.set_direction(-1);
  for (uint32_t dt : {12000u, 15000u, 19000u}) enc.add_edge(t += dt);
  EXPECT_EQ(enc.ticks(), 13);  // still forward
  for (uint32_t dt : {30000u, 18000u, 12000u, 10000u}) enc.add_edge(t += dt);
  EXPECT_EQ(enc.ticks(), 13 - 4);  // the first edge after the stop and on: backwards
  EXPECT_LT(enc.update(t + 1000), 0.0f);
}

TEST(EncoderSpeed, ReversalWithoutAGapAppliesAfterTheTimeBound) {
  // The wheel stopped just after an edge, so the edge back over the same slot came 8 ms later:
  // no gap shows the reversal. Edges keep coming every 10 ms the new way; after reverse_max_us
  // (200 ms) the commanded direction applies anyway, so the sign cannot stay wrong while the
  // wheel speeds up (the speed loop would then drive it ever faster the wrong way).
  EncoderSpeed enc;
  uint32_t t = 0;
  for (int k = 0; k < 10; ++k) enc.add_edge(t += 10000);
  enc.set_direction(-1);
  const uint32_t commanded_at = t;
  enc.add_edge(t += 8000);
  int32_t before_bound = 0;
  while (t < commanded_at + 400000) {
    enc.add_edge(t += 10000);
    enc.update(t + 500);
    if (t < commanded_at + 200000) before_bound = enc.ticks();
  }
  EXPECT_EQ(before_bound, 10 + 20);  // counted the old way until the bound ...
  EXPECT_EQ(enc.direction(), -1);    // ... then the new way
  EXPECT_LT(enc.ticks(), before_bound);
  EXPECT_LT(enc.update(t + 1000), 0.0f);
}

TEST(EncoderSpeed, StoppedWheelTakesANewDirectionAtOnceAndZeroGapRestoresTheOldRule) {
  EncoderSpeed stopped;
  stopped.set_direction(-1);
  EXPECT_EQ(stopped.direction(), -1);
  stopped.add_edge(1000);
  EXPECT_EQ(stopped.ticks(), -1);

  rover::sensing::EncoderSpeedParams p;
  p.reverse_gap_us = 0;
  EncoderSpeed instant(p);
  instant.add_edge(1000);
  instant.add_edge(11000);
  instant.set_direction(-1);
  EXPECT_EQ(instant.direction(), -1);
  instant.add_edge(21000);
  EXPECT_EQ(instant.ticks(), 1 + 1 - 1);
}

TEST(EncoderSpeed, FirstEdgeAfterAStopDoesNotUseTheStop) {
  EncoderSpeed enc;
  enc.add_edge(0);
  enc.add_edge(10000);
  EXPECT_NEAR(enc.update(15000), kEdgeM / 0.010, 1e-4);
  // Stopped for 2 s, then moving again at 10 ms per edge.
  enc.add_edge(2010000);
  EXPECT_EQ(enc.update(2015000), 0.0f);  // one edge of the new run: no interval yet
  enc.add_edge(2020000);
  EXPECT_NEAR(enc.update(2025000), kEdgeM / 0.010, 1e-4);
}

TEST(EncoderSpeed, DrainEmptiesTheIsrQueue) {
  EncoderEdgeQueue q;
  for (uint32_t k = 0; k < 10; ++k) q.push(1000u + k * 10000u);
  q.push(91500u);  // bounce
  EncoderSpeed enc;
  EXPECT_EQ(enc.drain(&q), 10u);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(enc.rejected_edges(), 1u);
  EXPECT_NEAR(enc.update(95000), kEdgeM / 0.010, 1e-4);
}

TEST(EncoderSpeed, ResetClearsEverything) {
  EncoderSpeed enc;
  enc.set_direction(-1);
  enc.add_edge(0);
  enc.add_edge(10000);
  enc.update(12000);
  enc.reset();
  EXPECT_EQ(enc.ticks(), 0);
  EXPECT_EQ(enc.accepted_edges(), 0u);
  EXPECT_EQ(enc.speed_m_s(), 0.0f);
  EXPECT_EQ(enc.direction(), 1);
  EXPECT_EQ(enc.update(20000), 0.0f);
}
