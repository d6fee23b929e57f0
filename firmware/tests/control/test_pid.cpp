// SPDX-License-Identifier: MIT
#include "rover/control/pid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using rover::control::Pid;
using rover::control::PidParams;

namespace {
PidParams gains(float kp, float ki, float kd) {
  PidParams p;
  p.kp = kp;
  p.ki = ki;
  p.kd = kd;
  return p;
}
}  // namespace

TEST(Pid, ProportionalOnly) {
  Pid pid(gains(2.5f, 0.0f, 0.0f));
  EXPECT_FLOAT_EQ(pid.update(1.0f, 0.2f, 0.02f), 2.0f);
  EXPECT_FLOAT_EQ(pid.update(-1.0f, 0.0f, 0.02f), -2.5f);
}

TEST(Pid, IntegralIsRectangularSum) {
  Pid pid(gains(0.0f, 4.0f, 0.0f));
  float u = 0.0f;
  for (int i = 0; i < 50; ++i) u = pid.update(1.0f, 0.5f, 0.02f);
  // 50 steps of ki * e * dt = 4 * 0.5 * 0.02.
  EXPECT_NEAR(u, 50 * 4.0f * 0.5f * 0.02f, 1e-5f);
  EXPECT_NEAR(pid.integral(), 2.0f, 1e-5f);
}

TEST(Pid, DerivativeOnMeasurementHasNoSetpointKick) {
  Pid pid(gains(0.0f, 0.0f, 1.0f));
  pid.update(0.0f, 0.0f, 0.02f);
  // A set-point step with a constant measurement: no derivative action.
  EXPECT_FLOAT_EQ(pid.update(10.0f, 0.0f, 0.02f), 0.0f);
  // A measurement ramp of 0.1 per 20 ms = 5 /s gives -kd * 5.
  EXPECT_NEAR(pid.update(10.0f, 0.1f, 0.02f), -5.0f, 1e-4f);
}

TEST(Pid, FirstCallHasNoDerivative) {
  Pid pid(gains(0.0f, 0.0f, 1.0f));
  EXPECT_FLOAT_EQ(pid.update(0.0f, 3.0f, 0.02f), 0.0f);
}

TEST(Pid, SeedDerivativeOnErrorKicksAtSetpointStep) {
  PidParams p = gains(0.0f, 0.0f, 0.5f);
  p.derivative_on_error = true;
  Pid pid(p);
  pid.update(0.0f, 0.0f, 0.02f);
  // Error jumps by 1 in 20 ms: D = 0.5 * 1 / 0.02 = 25.
  EXPECT_NEAR(pid.update(1.0f, 0.0f, 0.02f), 25.0f, 1e-4f);
}

TEST(Pid, ExternalRateIsUsedAsDerivative) {
  Pid pid(gains(1.0f, 0.0f, 0.3f));
  // Heading-loop form: e = 0.5 rad, gyro 2 rad/s -> 0.5 - 0.3 * 2.
  EXPECT_NEAR(pid.update_with_rate(0.5f, 0.0f, 2.0f, 0.02f), -0.1f, 1e-6f);
  EXPECT_NEAR(pid.update_error(0.5f, 2.0f, 0.02f), -0.1f, 1e-6f);
}

TEST(Pid, DerivativeFilterIsFirstOrder) {
  PidParams p = gains(0.0f, 0.0f, 1.0f);
  p.derivative_filter_s = 0.08f;
  Pid pid(p);
  pid.update_error(0.0f, 0.0f, 0.02f);
  // Step of the rate to -1 (D input +1): y1 = a, y2 = a + (1 - a) a with a = dt/(tau + dt) = 0.2.
  EXPECT_NEAR(pid.update_error(0.0f, -1.0f, 0.02f), 0.2f, 1e-6f);
  EXPECT_NEAR(pid.update_error(0.0f, -1.0f, 0.02f), 0.36f, 1e-6f);
}

TEST(Pid, OutputIsClampedAndReportedSaturated) {
  PidParams p = gains(10.0f, 0.0f, 0.0f);
  p.out_min = -1.0f;
  p.out_max = 2.0f;
  Pid pid(p);
  EXPECT_FLOAT_EQ(pid.update(1.0f, 0.0f, 0.02f), 2.0f);
  EXPECT_TRUE(pid.saturated());
  EXPECT_FLOAT_EQ(pid.update(-1.0f, 0.0f, 0.02f), -1.0f);
  EXPECT_FLOAT_EQ(pid.update(0.05f, 0.0f, 0.02f), 0.5f);
  EXPECT_FALSE(pid.saturated());
}

TEST(Pid, AntiWindupFreezesIntegralWhileSaturated) {
  PidParams p = gains(1.0f, 10.0f, 0.0f);
  p.out_min = -1.0f;
  p.out_max = 1.0f;
  Pid with(p);
  p.anti_windup = false;
  Pid without(p);
  for (int i = 0; i < 250; ++i) {  // 5 s of a large error
    with.update(5.0f, 0.0f, 0.02f);
    without.update(5.0f, 0.0f, 0.02f);
  }
  EXPECT_LE(with.integral(), 1.0f + 1e-6f);
  EXPECT_GT(without.integral(), 200.0f);
  // Reverse the error: the frozen controller leaves saturation at once, the wound-up one does not.
  EXPECT_LT(with.update(-1.0f, 0.0f, 0.02f), 0.5f);
  EXPECT_FLOAT_EQ(without.update(-1.0f, 0.0f, 0.02f), 1.0f);
}

TEST(Pid, AntiWindupStillIntegratesOutOfSaturation) {
  PidParams p = gains(0.0f, 10.0f, 0.0f);
  p.out_min = -1.0f;
  p.out_max = 1.0f;
  Pid pid(p);
  for (int i = 0; i < 100; ++i) pid.update(1.0f, 0.0f, 0.02f);
  const float before = pid.integral();
  pid.update(-1.0f, 0.0f, 0.02f);  // the increment points back into range: it must be applied
  EXPECT_NEAR(pid.integral(), before - 0.2f, 1e-5f);
}

TEST(Pid, IntegralLimits) {
  PidParams p = gains(0.0f, 100.0f, 0.0f);
  p.integral_min = -0.3f;
  p.integral_max = 0.4f;
  Pid pid(p);
  for (int i = 0; i < 100; ++i) pid.update(1.0f, 0.0f, 0.02f);
  EXPECT_FLOAT_EQ(pid.integral(), 0.4f);
  for (int i = 0; i < 100; ++i) pid.update(-1.0f, 0.0f, 0.02f);
  EXPECT_FLOAT_EQ(pid.integral(), -0.3f);
  pid.set_integral(5.0f);
  EXPECT_FLOAT_EQ(pid.integral(), 0.4f);
}

TEST(Pid, FeedforwardIsAddedInsideTheClamp) {
  PidParams p = gains(1.0f, 0.0f, 0.0f);
  p.out_max = 100.0f;
  Pid pid(p);
  EXPECT_FLOAT_EQ(pid.update(2.0f, 0.0f, 0.02f, 60.0f), 62.0f);
  EXPECT_FLOAT_EQ(pid.update(2.0f, 0.0f, 0.02f, 99.5f), 100.0f);
  EXPECT_TRUE(pid.saturated());
}

TEST(Pid, BadInputKeepsStateAndLastOutput) {
  Pid pid(gains(1.0f, 1.0f, 0.0f));
  const float u = pid.update(1.0f, 0.0f, 0.02f);
  const float i = pid.integral();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FLOAT_EQ(pid.update(1.0f, 0.0f, 0.0f), u);
  EXPECT_FLOAT_EQ(pid.update(1.0f, 0.0f, -0.02f), u);
  EXPECT_FLOAT_EQ(pid.update(nan, 0.0f, 0.02f), u);
  EXPECT_FLOAT_EQ(pid.update(1.0f, nan, 0.02f), u);
  EXPECT_FLOAT_EQ(pid.update_error(1.0f, nan, 0.02f), u);
  EXPECT_FLOAT_EQ(pid.update_error(1.0f, 0.0f, std::numeric_limits<float>::infinity()), u);
  EXPECT_FLOAT_EQ(pid.integral(), i);
}

TEST(Pid, ResetClearsEverything) {
  Pid pid(gains(1.0f, 1.0f, 1.0f));
  for (int i = 0; i < 10; ++i) pid.update(1.0f, 0.1f * static_cast<float>(i), 0.02f);
  pid.reset();
  EXPECT_FLOAT_EQ(pid.integral(), 0.0f);
  EXPECT_FLOAT_EQ(pid.last_output(), 0.0f);
  // No derivative memory: the first update after reset has D = 0.
  EXPECT_FLOAT_EQ(pid.update(0.0f, 0.0f, 0.02f), 0.0f);
}

TEST(Pid, PiRemovesSteadyStateErrorOnFirstOrderPlant) {
  // y' = (K u - y)/tau with K = 2, tau = 0.3 s; PI without error at steady state.
  PidParams p = gains(1.0f, 3.0f, 0.0f);
  p.out_min = -10.0f;
  p.out_max = 10.0f;
  Pid pid(p);
  double y = 0.0;
  const double dt = 0.02;
  for (int k = 0; k < 500; ++k) {
    const float u = pid.update(1.5f, static_cast<float>(y), static_cast<float>(dt));
    for (int s = 0; s < 20; ++s) y += (2.0 * static_cast<double>(u) - y) / 0.3 * (dt / 20.0);
  }
  EXPECT_NEAR(y, 1.5, 1e-3);
}
