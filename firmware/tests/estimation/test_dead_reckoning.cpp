// SPDX-License-Identifier: MIT
#include "rover/estimation/dead_reckoning.h"
#include "rover/math/angle.h"

#include <gtest/gtest.h>

#include <cmath>

using rover::estimation::arc_step;
using rover::estimation::DeadReckoning;
using rover::estimation::Pose;
using rover::math::angle_diff_rad;

namespace {

// Analytic circle (or line for w = 0) from (x0, y0, yaw0) at constant v, w, in double.
Pose analytic(const Pose& p0, double v, double w, double t) {
  Pose p;
  const double yaw0 = static_cast<double>(p0.yaw_rad);
  if (std::fabs(w) < 1e-12) {
    p.x_m = static_cast<float>(static_cast<double>(p0.x_m) + v * t * std::cos(yaw0));
    p.y_m = static_cast<float>(static_cast<double>(p0.y_m) + v * t * std::sin(yaw0));
  } else {
    p.x_m = static_cast<float>(static_cast<double>(p0.x_m) + v / w * (std::sin(yaw0 + w * t) - std::sin(yaw0)));
    p.y_m = static_cast<float>(static_cast<double>(p0.y_m) - v / w * (std::cos(yaw0 + w * t) - std::cos(yaw0)));
  }
  p.yaw_rad = rover::math::wrap_angle_rad(static_cast<float>(yaw0 + w * t));
  return p;
}

void run(DeadReckoning* dr, float v, float w, float dt, int steps) {
  for (int i = 0; i < steps; ++i) dr->predict(v, w, dt);
}

Pose make_pose(float x, float y, float yaw) {
  Pose p;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw;
  return p;
}

}  // namespace

TEST(DeadReckoning, StraightLineMatchesAnalyticBothVariants) {
  const Pose p0 = make_pose(1.0f, -2.0f, 0.3f);
  for (const auto& params : {DeadReckoning::default_params(), DeadReckoning::seed_params()}) {
    DeadReckoning dr(params, p0);
    run(&dr, 0.7f, 0.0f, 0.5f, 20);  // 10 s
    const Pose truth = analytic(p0, 0.7, 0.0, 10.0);
    EXPECT_NEAR(dr.pose().x_m, truth.x_m, 1e-5f);
    EXPECT_NEAR(dr.pose().y_m, truth.y_m, 1e-5f);
    EXPECT_FLOAT_EQ(dr.pose().yaw_rad, 0.3f);
    EXPECT_NEAR(dr.distance_m(), 7.0f, 1e-5f);
  }
}

TEST(DeadReckoning, ExactArcIsExactOnACircleAtAnyPeriod) {
  const Pose p0 = make_pose(0.5f, 0.25f, -1.0f);
  const float v = 0.7f, w = 1.0f;
  for (const float dt : {0.02f, 0.1f, 0.5f, 1.0f, 2.0f}) {
    DeadReckoning dr(DeadReckoning::default_params(), p0);
    const int steps = static_cast<int>(8.0f / dt + 0.5f);  // more than a full turn
    run(&dr, v, w, dt, steps);
    const Pose truth = analytic(p0, v, w, static_cast<double>(steps) * static_cast<double>(dt));
    EXPECT_NEAR(dr.pose().x_m, truth.x_m, 2e-5f) << "dt " << dt;
    EXPECT_NEAR(dr.pose().y_m, truth.y_m, 2e-5f) << "dt " << dt;
    EXPECT_NEAR(angle_diff_rad(dr.pose().yaw_rad, truth.yaw_rad), 0.0f, 1e-5f) << "dt " << dt;
  }
}

TEST(DeadReckoning, ExactArcInReverseAndClockwise) {
  const Pose p0 = make_pose(0.0f, 0.0f, 2.0f);
  DeadReckoning dr(DeadReckoning::default_params(), p0);
  run(&dr, -0.4f, -0.8f, 0.5f, 12);
  const Pose truth = analytic(p0, -0.4, -0.8, 6.0);
  EXPECT_NEAR(dr.pose().x_m, truth.x_m, 2e-5f);
  EXPECT_NEAR(dr.pose().y_m, truth.y_m, 2e-5f);
  EXPECT_NEAR(dr.distance_m(), 2.4f, 1e-5f);
}

TEST(DeadReckoning, SeedEulerErrsByHalfVTSquaredOmegaPerStep) {
  // MODEL.md section 8: at 0.7 m/s, 1 rad/s and T = 0.5 s the Euler step is off by ~ v T^2 w / 2.
  const float v = 0.7f, w = 1.0f, t = 0.5f;
  DeadReckoning euler(DeadReckoning::seed_params());
  DeadReckoning arc(DeadReckoning::default_params());
  euler.predict(v, w, t);
  arc.predict(v, w, t);
  const float ex = euler.pose().x_m - arc.pose().x_m;
  const float ey = euler.pose().y_m - arc.pose().y_m;
  const float err = std::sqrt(ex * ex + ey * ey);
  EXPECT_NEAR(err, 0.5f * v * t * t * w, 0.005f);  // 8.75 cm
  EXPECT_LT(ey, 0.0f);  // Euler keeps the start heading, so it falls outside (right of) a left turn
  // The error scales with T^2: halving the period quarters it.
  DeadReckoning euler2(DeadReckoning::seed_params());
  DeadReckoning arc2(DeadReckoning::default_params());
  euler2.predict(v, w, 0.5f * t);
  arc2.predict(v, w, 0.5f * t);
  const float err2 = std::hypot(euler2.pose().x_m - arc2.pose().x_m, euler2.pose().y_m - arc2.pose().y_m);
  EXPECT_NEAR(err / err2, 4.0f, 0.1f);
}

TEST(DeadReckoning, SeedEulerDriftsOffTheCircle) {
  const Pose p0;
  DeadReckoning euler(DeadReckoning::seed_params(), p0);
  DeadReckoning arc(DeadReckoning::default_params(), p0);
  float worst_euler = 0.0f, worst_arc = 0.0f;
  for (int i = 1; i <= 24; ++i) {  // two turns at T = 0.5 s
    euler.predict(0.7f, 1.0f, 0.5f);
    arc.predict(0.7f, 1.0f, 0.5f);
    const Pose truth = analytic(p0, 0.7, 1.0, 0.5 * i);
    worst_euler = std::max(worst_euler, std::hypot(euler.pose().x_m - truth.x_m, euler.pose().y_m - truth.y_m));
    worst_arc = std::max(worst_arc, std::hypot(arc.pose().x_m - truth.x_m, arc.pose().y_m - truth.y_m));
  }
  // The Euler polygon runs on a circle of radius v T / (2 sin(w T / 2)) around a shifted centre.
  EXPECT_GT(worst_euler, 0.15f);
  EXPECT_LT(worst_arc, 1e-4f);
}

TEST(DeadReckoning, TinyYawRateHasNoCancellation) {
  // v/w (sin(yaw + wT) - sin yaw) in float would lose every digit here; the sinc form does not.
  float dx = 0.0f, dy = 0.0f;
  arc_step(0.7f, 0.5f, 1e-7f, 0.5f, &dx, &dy);
  EXPECT_NEAR(dx, 0.25f * std::cos(0.7f), 1e-7f);
  EXPECT_NEAR(dy, 0.25f * std::sin(0.7f), 1e-7f);
  arc_step(0.0f, 0.5f, 0.0f, 0.5f, &dx, &dy);
  EXPECT_FLOAT_EQ(dx, 0.25f);
  EXPECT_FLOAT_EQ(dy, 0.0f);
}

TEST(DeadReckoning, PivotTurnDoesNotMove) {
  DeadReckoning dr;
  run(&dr, 0.0f, 2.0f, 0.02f, 50);
  EXPECT_FLOAT_EQ(dr.pose().x_m, 0.0f);
  EXPECT_FLOAT_EQ(dr.pose().y_m, 0.0f);
  EXPECT_NEAR(dr.pose().yaw_rad, 2.0f, 1e-5f);
  EXPECT_FLOAT_EQ(dr.distance_m(), 0.0f);
}

TEST(DeadReckoning, YawWrapsAndStaysInRange) {
  DeadReckoning dr;
  for (int i = 0; i < 1000; ++i) {
    dr.predict(0.3f, 1.3f, 0.05f);
    ASSERT_GT(dr.pose().yaw_rad, -rover::math::kPi);
    ASSERT_LE(dr.pose().yaw_rad, rover::math::kPi);
  }
}

TEST(DeadReckoning, UpdateHeadingReplacesTheIntegratedYaw) {
  DeadReckoning dr;
  dr.predict(0.5f, 0.2f, 0.5f);
  EXPECT_TRUE(dr.update_heading(4.0f));
  EXPECT_NEAR(dr.pose().yaw_rad, 4.0f - rover::math::kTwoPi, 1e-6f);
  EXPECT_FALSE(dr.update_heading(NAN));
  EXPECT_EQ(dr.status().heading_accepted, 1u);
  EXPECT_EQ(dr.status().heading_rejected, 1u);
  // The next step goes along the new heading.
  const Pose before = dr.pose();
  dr.predict(1.0f, 0.0f, 1.0f);
  EXPECT_NEAR(dr.pose().x_m - before.x_m, std::cos(before.yaw_rad), 1e-6f);
  EXPECT_NEAR(dr.pose().y_m - before.y_m, std::sin(before.yaw_rad), 1e-6f);
}

TEST(DeadReckoning, IgnoresGpsAndBadInputs) {
  DeadReckoning dr;
  EXPECT_FALSE(dr.update_gps(10.0f, 10.0f));
  dr.predict(NAN, 0.0f, 0.1f);
  dr.predict(1.0f, INFINITY, 0.1f);
  dr.predict(1.0f, 0.0f, -0.1f);
  dr.predict(1.0f, 0.0f, 0.0f);
  EXPECT_FLOAT_EQ(dr.pose().x_m, 0.0f);
  EXPECT_FLOAT_EQ(dr.pose().y_m, 0.0f);
  EXPECT_FLOAT_EQ(dr.distance_m(), 0.0f);
}

TEST(DeadReckoning, ResetStartsOver) {
  DeadReckoning dr;
  dr.predict(1.0f, 0.5f, 1.0f);
  dr.reset(make_pose(3.0f, 4.0f, -7.0f));
  EXPECT_FLOAT_EQ(dr.pose().x_m, 3.0f);
  EXPECT_NEAR(dr.pose().yaw_rad, -7.0f + rover::math::kTwoPi, 1e-6f);
  EXPECT_FLOAT_EQ(dr.distance_m(), 0.0f);
}

TEST(DeadReckoning, OdometryHelpers) {
  EXPECT_FLOAT_EQ(rover::estimation::odometry_speed_m_s(0.4f, 0.6f), 0.5f);
  // MODEL.md section 5: w = (v_r - v_l)/(alpha B); alpha = 1.9, B = 0.131 m.
  EXPECT_NEAR(rover::estimation::odometry_yaw_rate_rad_s(0.4f, 0.6f, 1.9f, 0.131f), 0.2f / (1.9f * 0.131f), 1e-6f);
  EXPECT_LT(rover::estimation::odometry_yaw_rate_rad_s(0.6f, 0.4f, 1.0f, 0.131f), 0.0f);  // right turn
}
