// SPDX-License-Identifier: MIT
#include "rover/estimation/heading_fusion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "estimation/noise.h"

using rover::estimation::HeadingFusion;
using rover::math::angle_diff_rad;
using rover::math::deg_to_rad;
using rover::math::kPi;
using rover::math::wrap_angle_rad;
using rover_test::Noise;

namespace {

constexpr float kDt = 0.02f;  // 50 Hz sensor loop

// Truth heading and its rate: a slow weave on top of a constant turn.
struct Truth {
  float yaw0;
  float rate0;
  float yaw(float t) const { return wrap_angle_rad(yaw0 + rate0 * t + 0.3f * std::sin(0.2f * t)); }
  float rate(float t) const { return rate0 + 0.06f * std::cos(0.2f * t); }
};

// Runs the fusion from t0 for duration_s with a gyro bias and noise; `compass` maps (t, true yaw)
// to (reading, valid). Returns the largest heading error seen after settle_s.
template <typename CompassFn>
float run(HeadingFusion* f, const Truth& truth, float t0, float duration_s, float bias, Noise* noise,
          CompassFn compass, float settle_s = 0.0f) {
  float worst = 0.0f;
  const int n = static_cast<int>(duration_s / kDt + 0.5f);
  for (int i = 0; i < n; ++i) {
    const float t = t0 + static_cast<float>(i + 1) * kDt;
    const float tm = t - 0.5f * kDt;  // the gyro sees the mean rate over the step
    const float gyro = truth.rate(tm) + bias + noise->gauss(0.005f);
    bool valid = true;
    const float reading = compass(t, truth.yaw(t), &valid);
    f->step(gyro, reading, valid, kDt);
    if (t - t0 >= settle_s) worst = std::max(worst, std::fabs(angle_diff_rad(f->yaw_rad(), truth.yaw(t))));
  }
  return worst;
}

}  // namespace

TEST(HeadingFusion, InitialisesFromFirstValidCompass) {
  HeadingFusion f;
  EXPECT_FALSE(f.initialised());
  f.step(0.5f, 1.0f, false, kDt);
  f.step(0.5f, 1.0f, false, kDt);
  EXPECT_FALSE(f.initialised());
  EXPECT_EQ(f.status().compass_invalid, 2u);
  // First valid reading is taken as is, however far from the gyro-integrated value.
  f.step(0.0f, -2.5f, true, kDt);
  EXPECT_TRUE(f.initialised());
  EXPECT_FLOAT_EQ(f.yaw_rad(), -2.5f);
  EXPECT_EQ(f.status().compass_accepted, 1u);
}

TEST(HeadingFusion, LearnsConstantGyroBias) {
  HeadingFusion f;
  Noise noise(1);
  const Truth truth{0.4f, 0.15f};
  const float bias = 0.03f;  // 1.7 deg/s, a typical uncalibrated MPU6050 offset
  const float worst = run(&f, truth, 0.0f, 120.0f, bias, &noise,
                          [&](float, float yaw, bool* valid) {
                            *valid = true;
                            return wrap_angle_rad(yaw + noise.gauss(deg_to_rad(1.0f)));
                          },
                          60.0f);
  EXPECT_NEAR(f.bias_rad_s(), bias, 0.003f);
  EXPECT_LT(worst, deg_to_rad(1.0f));
  EXPECT_EQ(f.status().compass_rejected, 0u);
}

TEST(HeadingFusion, RejectsCompassDisturbanceAndCoastsOnGyro) {
  HeadingFusion f;
  Noise noise(2);
  const Truth truth{-1.0f, 0.1f};
  const float bias = -0.02f;
  auto clean = [&](float, float yaw, bool* valid) {
    *valid = true;
    return wrap_angle_rad(yaw + noise.gauss(deg_to_rad(1.0f)));
  };
  run(&f, truth, 0.0f, 90.0f, bias, &noise, clean);
  ASSERT_NEAR(f.bias_rad_s(), bias, 0.003f);
  const uint32_t rejected_before = f.status().compass_rejected;
  // 4 s next to a steel frame: the compass reads 40 deg off, shorter than the re-open time.
  const float worst = run(&f, truth, 90.0f, 4.0f, bias, &noise, [&](float, float yaw, bool* valid) {
    *valid = true;
    return wrap_angle_rad(yaw + deg_to_rad(40.0f));
  });
  EXPECT_LT(worst, deg_to_rad(1.0f));
  EXPECT_GE(f.status().compass_rejected - rejected_before, 190u);
  EXPECT_EQ(f.status().reopened, 0u);
  // Back to clean readings: accepted again, still on track.
  const uint32_t accepted_before = f.status().compass_accepted;
  const float after = run(&f, truth, 94.0f, 10.0f, bias, &noise, clean);
  EXPECT_LT(after, deg_to_rad(1.0f));
  EXPECT_GT(f.status().compass_accepted - accepted_before, 400u);
}

TEST(HeadingFusion, IgnoresReadingsFlaggedInvalid) {
  HeadingFusion f;
  f.reset(0.5f);
  for (int i = 0; i < 100; ++i) f.step(0.0f, 2.0f, false, kDt);
  EXPECT_FLOAT_EQ(f.yaw_rad(), 0.5f);
  EXPECT_EQ(f.status().compass_invalid, 100u);
  EXPECT_EQ(f.status().compass_accepted, 0u);
}

TEST(HeadingFusion, RecoversFromWrongInitialHeading) {
  HeadingFusion::Params p;
  p.init_from_compass = false;
  HeadingFusion f(p);
  f.reset(0.0f);  // we believe East, the robot points at 2 rad
  Noise noise(3);
  const Truth truth{2.0f, 0.05f};
  const float worst_late = run(&f, truth, 0.0f, 30.0f, 0.0f, &noise,
                               [&](float, float yaw, bool* valid) {
                                 *valid = true;
                                 return wrap_angle_rad(yaw + noise.gauss(deg_to_rad(1.0f)));
                               },
                               p.reopen_after_s + 1.0f);
  EXPECT_EQ(f.status().reopened, 1u);
  EXPECT_LT(worst_late, deg_to_rad(2.0f));
}

TEST(HeadingFusion, RecoversWhenTheFirstCompassReadingWasDisturbed) {
  HeadingFusion f;
  Noise noise(4);
  const Truth truth{1.0f, 0.0f};
  const float worst_late = run(&f, truth, 0.0f, 20.0f, 0.0f, &noise,
                               [&](float t, float yaw, bool* valid) {
                                 *valid = true;
                                 const float off = t < 0.05f ? deg_to_rad(90.0f) : 0.0f;
                                 return wrap_angle_rad(yaw + off + noise.gauss(deg_to_rad(1.0f)));
                               },
                               8.0f);
  EXPECT_EQ(f.status().reopened, 1u);
  EXPECT_LT(worst_late, deg_to_rad(2.0f));
}

TEST(HeadingFusion, DoesNotReopenOnAMovingDisturbance) {
  HeadingFusion f;
  Noise noise(5);
  const Truth truth{0.0f, 0.0f};
  auto clean = [&](float, float yaw, bool* valid) {
    *valid = true;
    return wrap_angle_rad(yaw + noise.gauss(deg_to_rad(1.0f)));
  };
  run(&f, truth, 0.0f, 30.0f, 0.0f, &noise, clean);  // settle: the first reading's noise decays
  // Driving past a magnet for 12 s: the deflection sweeps 20 -> 70 deg, never a constant offset.
  const float worst = run(&f, truth, 30.0f, 12.0f, 0.0f, &noise, [&](float t, float yaw, bool* valid) {
    *valid = true;
    return wrap_angle_rad(yaw + deg_to_rad(20.0f + 50.0f * std::fabs(std::sin(0.5f * (t - 30.0f)))));
  });
  EXPECT_EQ(f.status().reopened, 0u);
  EXPECT_LT(worst, deg_to_rad(1.0f));
}

TEST(HeadingFusion, WrapsThroughPlusMinusPi) {
  HeadingFusion f;
  Noise noise(6);
  const Truth truth{2.5f, 1.0f};  // about 3 turns in 20 s, crossing the seam each turn
  float worst = 0.0f;
  const int n = static_cast<int>(20.0f / kDt);
  for (int i = 0; i < n; ++i) {
    const float t = static_cast<float>(i + 1) * kDt;
    const float gyro = truth.rate(t - 0.5f * kDt) + noise.gauss(0.005f);
    f.step(gyro, wrap_angle_rad(truth.yaw(t) + noise.gauss(deg_to_rad(1.0f))), true, kDt);
    EXPECT_GT(f.yaw_rad(), -kPi);
    EXPECT_LE(f.yaw_rad(), kPi);
    // After the first reading's noise has decayed (time constant ~ 2/Kp = 6.7 s).
    if (t > 10.0f) worst = std::max(worst, std::fabs(angle_diff_rad(f.yaw_rad(), truth.yaw(t))));
  }
  EXPECT_LT(worst, deg_to_rad(1.5f));
  EXPECT_EQ(f.status().compass_rejected, 0u);
}

TEST(HeadingFusion, CorrectsAcrossTheSeamTheShortWay) {
  HeadingFusion f;
  f.reset(kPi - 0.05f);
  // Compass just across the seam (-pi + 0.05): the innovation is +0.1 rad, inside the gate.
  f.step(0.0f, -kPi + 0.05f, true, kDt);
  EXPECT_GT(f.yaw_rad(), kPi - 0.05f);  // moved up towards the seam, not down through zero
  for (int i = 0; i < 5000; ++i) f.step(0.0f, -kPi + 0.05f, true, kDt);
  EXPECT_NEAR(angle_diff_rad(f.yaw_rad(), -kPi + 0.05f), 0.0f, 1e-3f);
  EXPECT_EQ(f.status().compass_rejected, 0u);
}

TEST(HeadingFusion, DefaultGainsDoNotDependOnTheSampleRate) {
  // Same constant compass offset, two loop rates: the heading after 3 s must agree.
  float yaw_end[2];
  const float dts[2] = {0.01f, 0.05f};
  for (int k = 0; k < 2; ++k) {
    HeadingFusion::Params p;
    p.bias_gain_per_s2 = 0.0f;
    HeadingFusion f(p);
    f.reset(0.0f);
    const int n = static_cast<int>(3.0f / dts[k] + 0.5f);
    for (int i = 0; i < n; ++i) f.step(0.0f, 0.2f, true, dts[k]);
    yaw_end[k] = f.yaw_rad();
  }
  const float expected = 0.2f * (1.0f - std::exp(-0.3f * 3.0f));
  EXPECT_NEAR(yaw_end[0], expected, 2e-3f);
  EXPECT_NEAR(yaw_end[1], expected, 4e-3f);
}

TEST(HeadingFusion, SeedRuleTakesCompassInsideGate) {
  HeadingFusion f(HeadingFusion::seed_params());
  f.step(0.0f, 0.3f, true, kDt);  // initialise
  f.step(0.2f, 0.35f, true, kDt);  // prediction 0.304, compass 0.35: the compass value itself
  EXPECT_FLOAT_EQ(f.yaw_rad(), 0.35f);
  EXPECT_FLOAT_EQ(f.bias_rad_s(), 0.0f);
  // Outside the 15 deg gate the prediction wins.
  f.step(0.5f, 0.35f + deg_to_rad(30.0f), true, kDt);
  EXPECT_NEAR(f.yaw_rad(), 0.36f, 1e-6f);
  EXPECT_EQ(f.status().compass_rejected, 1u);
}

TEST(HeadingFusion, SeedGyroThresholdZeroesSmallRates) {
  HeadingFusion f(HeadingFusion::seed_params());
  f.reset(1.0f);
  // 0.5 deg/s is below the 1 deg/s threshold: no drift at all.
  for (int i = 0; i < 500; ++i) f.step(deg_to_rad(0.5f), 0.0f, false, kDt);
  EXPECT_FLOAT_EQ(f.yaw_rad(), 1.0f);
  // 2 deg/s is integrated.
  for (int i = 0; i < 500; ++i) f.step(deg_to_rad(2.0f), 0.0f, false, kDt);
  EXPECT_NEAR(f.yaw_rad(), 1.0f + deg_to_rad(20.0f), 1e-4f);
  EXPECT_FLOAT_EQ(f.rate_rad_s(), deg_to_rad(2.0f));
}

TEST(HeadingFusion, SeedRuleNeverRecoversFromAWrongHeading) {
  // The baseline's flaw the default fixes: outside the gate the compass is ignored for ever.
  HeadingFusion f(HeadingFusion::seed_params());
  f.reset(0.0f);
  for (int i = 0; i < 3000; ++i) f.step(0.0f, 1.5f, true, kDt);
  EXPECT_FLOAT_EQ(f.yaw_rad(), 0.0f);
  EXPECT_EQ(f.status().compass_accepted, 0u);
}

TEST(HeadingFusion, BadInputsDoNotPoisonTheState) {
  HeadingFusion f;
  f.reset(0.2f);
  f.step(NAN, 0.2f, true, kDt);
  f.step(0.1f, NAN, true, kDt);
  f.step(0.1f, INFINITY, true, kDt);
  f.step(0.1f, 0.2f, true, NAN);
  f.step(0.1f, 0.2f, true, -1.0f);
  EXPECT_TRUE(std::isfinite(f.yaw_rad()));
  EXPECT_TRUE(std::isfinite(f.bias_rad_s()));
  EXPECT_NEAR(f.yaw_rad(), 0.2f, 0.01f);
  EXPECT_EQ(f.status().compass_invalid, 2u);
}

TEST(HeadingFusion, BiasIsClamped) {
  HeadingFusion::Params p;
  p.max_bias_rad_s = 0.05f;
  p.gate_rad = kPi;  // accept everything so the loop keeps pushing the bias
  p.reopen_after_s = 0.0f;
  HeadingFusion f(p);
  f.reset(0.0f);
  // A gyro that reads 0.5 rad/s too much for 100 s: the bias estimate saturates at the clamp.
  for (int i = 0; i < 5000; ++i) f.step(0.5f, 0.0f, true, kDt);
  EXPECT_FLOAT_EQ(f.bias_rad_s(), 0.05f);
}

TEST(HeadingFusion, SparseCompassCorrectsAsFastAsADenseOne) {
  // The compass arrives at a fraction of the gyro rate (15 Hz vs 100 Hz on the robot). Its gains
  // act per second of compass time, so learning the bias must not slow down by that ratio.
  const float bias = 0.02f, yaw = 0.3f, dt = 0.01f;
  HeadingFusion dense, sparse;
  for (int k = 0; k < 3000; ++k) {  // 30 s
    dense.step(bias, yaw, true, dt);
    sparse.step(bias, yaw, k % 7 == 0, dt);
  }
  EXPECT_NEAR(dense.bias_rad_s(), bias, 0.15f * bias);
  EXPECT_NEAR(sparse.bias_rad_s(), bias, 0.15f * bias);
  EXPECT_NEAR(angle_diff_rad(sparse.yaw_rad(), yaw), 0.0f, deg_to_rad(0.5f));
}

TEST(HeadingFusion, SetBiasReplacesTheEstimateWithinTheClamp) {
  HeadingFusion f;
  f.reset(0.0f);
  f.set_bias_rad_s(0.03f);
  EXPECT_FLOAT_EQ(f.bias_rad_s(), 0.03f);
  // The gyro reading 0.03 rad/s at rest is then no turn at all.
  for (int i = 0; i < 500; ++i) f.step(0.03f, 0.0f, false, kDt);
  EXPECT_NEAR(f.yaw_rad(), 0.0f, 1e-5f);
  EXPECT_FLOAT_EQ(f.rate_rad_s(), 0.0f);
  f.set_bias_rad_s(1.0f);
  EXPECT_FLOAT_EQ(f.bias_rad_s(), f.params().max_bias_rad_s);
  f.set_bias_rad_s(-1.0f);
  EXPECT_FLOAT_EQ(f.bias_rad_s(), -f.params().max_bias_rad_s);
  f.set_bias_rad_s(std::nanf(""));
  EXPECT_FLOAT_EQ(f.bias_rad_s(), -f.params().max_bias_rad_s);  // ignored
  f.set_bias_rad_s(0.0f);
  EXPECT_FLOAT_EQ(f.bias_rad_s(), 0.0f);
}
