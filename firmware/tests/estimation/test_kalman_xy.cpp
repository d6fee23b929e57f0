// SPDX-License-Identifier: MIT
#include "rover/estimation/kalman_xy.h"
#include "rover/math/angle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "estimation/noise.h"

using rover::estimation::KalmanXy;
using rover::estimation::Pose;
using rover::math::Mat2;
using rover_test::Noise;

namespace {

constexpr float kOdoDt = 0.1f;  // odometry at 10 Hz
constexpr int kGpsEvery = 10;   // GPS at 1 Hz

Pose make_pose(float x, float y, float yaw) {
  Pose p;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw;
  return p;
}

// Truth: constant speed v and yaw rate w from the origin heading yaw0 (line when w = 0).
struct Truth {
  double v, w, yaw0;
  double yaw(double t) const { return yaw0 + w * t; }
  double x(double t) const { return std::fabs(w) < 1e-12 ? v * t * std::cos(yaw0) : v / w * (std::sin(yaw(t)) - std::sin(yaw0)); }
  double y(double t) const { return std::fabs(w) < 1e-12 ? v * t * std::sin(yaw0) : -v / w * (std::cos(yaw(t)) - std::cos(yaw0)); }
};

bool symmetric_pd(const Mat2& p) {
  if (p(0, 1) != p(1, 0)) return false;
  Mat2 l;
  return rover::math::cholesky(p, &l);
}

struct RunResult {
  float final_error_m;
  float mean_late_error_m;
  bool always_spd;
};

// Drives the filter along the truth with noisy speed and heading, GPS with sigma_gps.
RunResult drive(KalmanXy* kf, const Truth& truth, float duration_s, float sigma_gps, Noise* noise) {
  RunResult r{0.0f, 0.0f, true};
  const int n = static_cast<int>(duration_s / kOdoDt + 0.5f);
  double late_sum = 0.0;
  int late_n = 0;
  for (int i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) * static_cast<double>(kOdoDt);
    const float v_meas = static_cast<float>(truth.v) + noise->gauss(0.02f);
    kf->predict(v_meas, static_cast<float>(truth.w), kOdoDt);
    kf->update_heading(static_cast<float>(truth.yaw(t)) + noise->gauss(0.02f));
    if (i % kGpsEvery == 0) {
      kf->update_gps(static_cast<float>(truth.x(t)) + noise->gauss(sigma_gps),
                     static_cast<float>(truth.y(t)) + noise->gauss(sigma_gps), sigma_gps);
    }
    r.always_spd = r.always_spd && symmetric_pd(kf->covariance());
    const float err = static_cast<float>(std::hypot(static_cast<double>(kf->pose().x_m) - truth.x(t),
                                                    static_cast<double>(kf->pose().y_m) - truth.y(t)));
    r.final_error_m = err;
    if (i > n / 2) {
      late_sum += static_cast<double>(err);
      ++late_n;
    }
  }
  r.mean_late_error_m = static_cast<float>(late_sum / late_n);
  return r;
}

}  // namespace

TEST(KalmanXy, ConvergesOnAStraightLineWithNoisyGps) {
  KalmanXy kf(KalmanXy::default_params(), make_pose(5.0f, -4.0f, 0.4f));  // starts 6.4 m off
  Noise noise(11);
  const RunResult r = drive(&kf, Truth{0.5, 0.0, 0.4}, 120.0f, 2.0f, &noise);
  EXPECT_TRUE(r.always_spd);
  EXPECT_LT(r.mean_late_error_m, 0.8f);
  EXPECT_LT(r.final_error_m, 1.5f);
  EXPECT_LT(kf.covariance()(0, 0), 1.0f);  // far below the 4 m^2 of a single fix
}

TEST(KalmanXy, ConvergesOnACircleWithNoisyGps) {
  KalmanXy kf(KalmanXy::default_params(), make_pose(-3.0f, 3.0f, 0.0f));
  Noise noise(12);
  const RunResult r = drive(&kf, Truth{0.5, 0.2, 0.0}, 150.0f, 2.0f, &noise);
  EXPECT_TRUE(r.always_spd);
  EXPECT_LT(r.mean_late_error_m, 0.8f);
  EXPECT_LT(r.final_error_m, 1.5f);
}

TEST(KalmanXy, PredictIsExactArcWithoutNoise) {
  KalmanXy kf;
  for (int i = 0; i < 20; ++i) kf.predict(0.7f, 1.0f, 0.5f);
  const Truth t{0.7, 1.0, 0.0};
  EXPECT_NEAR(kf.pose().x_m, static_cast<float>(t.x(10.0)), 2e-5f);
  EXPECT_NEAR(kf.pose().y_m, static_cast<float>(t.y(10.0)), 2e-5f);
}

TEST(KalmanXy, ProcessNoiseHasHeadingTermAcrossTrack) {
  KalmanXy::Params p;
  p.q_floor_m2_s = 0.0f;
  p.initial_sigma_m = 1e-3f;
  const float v = 1.0f, t = 0.5f;
  const float along = (p.sigma_v_m_s * t) * (p.sigma_v_m_s * t);
  const float across = (v * p.sigma_yaw_rad * t) * (v * p.sigma_yaw_rad * t);
  ASSERT_GT(across, 0.5f * along);  // the heading term matters at these values
  {
    KalmanXy kf(p, make_pose(0.0f, 0.0f, 0.0f));  // driving East: across track is y
    const Mat2 p0 = kf.covariance();
    kf.predict(v, 0.0f, t);
    EXPECT_NEAR(kf.covariance()(0, 0) - p0(0, 0), along, 1e-7f);
    EXPECT_NEAR(kf.covariance()(1, 1) - p0(1, 1), across, 1e-7f);
    EXPECT_NEAR(kf.covariance()(0, 1), 0.0f, 1e-9f);
  }
  {
    KalmanXy kf(p, make_pose(0.0f, 0.0f, rover::math::kPi / 2.0f));  // driving North: across is x
    const Mat2 p0 = kf.covariance();
    kf.predict(v, 0.0f, t);
    EXPECT_NEAR(kf.covariance()(0, 0) - p0(0, 0), across, 1e-7f);
    EXPECT_NEAR(kf.covariance()(1, 1) - p0(1, 1), along, 1e-7f);
  }
  {
    KalmanXy kf(p, make_pose(0.0f, 0.0f, rover::math::kPi / 4.0f));  // diagonal: correlated
    kf.predict(v, 0.0f, t);
    EXPECT_NEAR(kf.covariance()(0, 1), 0.5f * (along - across), 1e-7f);
    EXPECT_TRUE(symmetric_pd(kf.covariance()));
  }
  // Standing still there is no across-track term: P grows by the speed noise and the floor only.
  KalmanXy::Params ps;
  ps.initial_sigma_m = 0.1f;
  KalmanXy still(ps);
  const Mat2 before = still.covariance();
  still.predict(0.0f, 0.0f, 1.0f);
  const float expected_along = ps.sigma_v_m_s * ps.sigma_v_m_s + ps.q_floor_m2_s;
  EXPECT_NEAR(still.covariance()(0, 0) - before(0, 0), expected_along, 1e-6f);
  EXPECT_NEAR(still.covariance()(1, 1) - before(1, 1), ps.q_floor_m2_s, 1e-6f);
}

TEST(KalmanXy, GateRejectsA20mJumpAndAcceptsNormalFixes) {
  KalmanXy kf(KalmanXy::default_params(), make_pose(0.0f, 0.0f, 0.0f));
  Noise noise(13);
  drive(&kf, Truth{0.0, 0.0, 0.0}, 60.0f, 2.0f, &noise);  // stationary, converged
  const uint32_t rejected_normal = kf.status().gps_rejected;
  EXPECT_LE(rejected_normal, 4u);  // 60 fixes at a 1 % gate: 0.6 expected
  EXPECT_GE(kf.status().gps_accepted, 56u);
  const Pose before = kf.pose();
  EXPECT_FALSE(kf.update_gps(before.x_m + 20.0f, before.y_m, 2.0f));
  EXPECT_GT(kf.last_innovation_chi2(), 9.21f);
  EXPECT_EQ(kf.status().gps_rejected, rejected_normal + 1u);
  EXPECT_FLOAT_EQ(kf.pose().x_m, before.x_m);
  EXPECT_FLOAT_EQ(kf.pose().y_m, before.y_m);
  // A normal fix right after is still accepted.
  EXPECT_TRUE(kf.update_gps(before.x_m + 1.0f, before.y_m - 1.0f, 2.0f));
}

TEST(KalmanXy, ReinitialisesAfterALongRunOfRejections) {
  KalmanXy::Params p;
  p.initial_sigma_m = 0.5f;
  KalmanXy kf(p, make_pose(0.0f, 0.0f, 0.0f));
  // 1 Hz fixes 30 m away: rejected until they have disagreed for reset_after_s = 10 s.
  EXPECT_FALSE(kf.update_gps(30.0f, 0.0f, 2.0f));
  for (int s = 1; s < 10; ++s) {
    for (int i = 0; i < 10; ++i) kf.predict(0.0f, 0.0f, 0.1f);
    EXPECT_FALSE(kf.update_gps(30.0f, 0.0f, 2.0f)) << "at " << s << " s";
  }
  for (int i = 0; i < 10; ++i) kf.predict(0.0f, 0.0f, 0.1f);
  EXPECT_TRUE(kf.update_gps(30.0f, 0.0f, 2.0f));
  EXPECT_FLOAT_EQ(kf.pose().x_m, 30.0f);
  EXPECT_FLOAT_EQ(kf.covariance()(0, 0), 4.0f);
  EXPECT_EQ(kf.status().gps_resets, 1u);
}

TEST(KalmanXy, AShortJumpAtAHighRateDoesNotReinitialise) {
  // 5 s of a 10 Hz receiver off by 20 m is 50 rejections, but shorter than reset_after_s.
  KalmanXy::Params p;
  p.initial_sigma_m = 0.5f;
  KalmanXy kf(p, make_pose(0.0f, 0.0f, 0.0f));
  for (int i = 0; i < 50; ++i) {
    kf.predict(0.0f, 0.0f, 0.1f);
    EXPECT_FALSE(kf.update_gps(20.0f, 0.0f, 2.0f));
  }
  EXPECT_EQ(kf.status().gps_resets, 0u);
  EXPECT_LT(std::fabs(kf.pose().x_m), 1e-6f);
  kf.predict(0.0f, 0.0f, 0.1f);
  EXPECT_TRUE(kf.update_gps(0.5f, 0.0f, 2.0f));  // the run ends with the first good fix
  EXPECT_EQ(kf.status().gps_resets, 0u);
}

TEST(KalmanXy, SeedVariantAcceptsEveryFix) {
  KalmanXy kf(KalmanXy::seed_params(), make_pose(0.0f, 0.0f, 0.0f));
  Noise noise(14);
  drive(&kf, Truth{0.0, 0.0, 0.0}, 60.0f, 2.0f, &noise);
  const float x_before = kf.pose().x_m;
  EXPECT_TRUE(kf.update_gps(x_before + 20.0f, 0.0f, 2.0f));
  EXPECT_GT(kf.pose().x_m - x_before, 0.1f);  // the jump pulls the estimate
  EXPECT_EQ(kf.status().gps_rejected, 0u);
}

TEST(KalmanXy, UpdateIsTheLinearKalmanFormula) {
  // One update from P = diag(4, 1), R = I: K = P (P + R)^-1 = diag(0.8, 0.5).
  // Make P = diag(4, 1): reset with sigma 1, then one predict along x with speed noise sqrt(3).
  KalmanXy::Params p;
  p.sigma_v_m_s = std::sqrt(3.0f);
  p.q_floor_m2_s = 0.0f;
  p.sigma_yaw_rad = 0.0f;
  KalmanXy kf2(p);
  kf2.reset(make_pose(0.0f, 0.0f, 0.0f), 1.0f);
  kf2.predict(0.0f, 0.0f, 1.0f);
  ASSERT_NEAR(kf2.covariance()(0, 0), 4.0f, 1e-5f);
  ASSERT_NEAR(kf2.covariance()(1, 1), 1.0f, 1e-5f);
  EXPECT_TRUE(kf2.update_gps(1.0f, 1.0f, 1.0f));
  EXPECT_NEAR(kf2.pose().x_m, 0.8f, 1e-5f);
  EXPECT_NEAR(kf2.pose().y_m, 0.5f, 1e-5f);
  EXPECT_NEAR(kf2.covariance()(0, 0), 0.8f, 1e-5f);  // (1 - K) P
  EXPECT_NEAR(kf2.covariance()(1, 1), 0.5f, 1e-5f);
}

TEST(KalmanXy, DefaultSigmaAndBadFixes) {
  KalmanXy kf;
  EXPECT_FALSE(kf.update_gps(NAN, 0.0f));
  EXPECT_FALSE(kf.update_gps(0.0f, INFINITY));
  EXPECT_EQ(kf.status().gps_rejected, 2u);
  EXPECT_TRUE(kf.update_gps(1.0f, 1.0f));  // sigma 0: params.gps_sigma_m
  EXPECT_TRUE(std::isfinite(kf.pose().x_m));
  kf.predict(NAN, 0.0f, 0.1f);
  EXPECT_TRUE(std::isfinite(kf.pose().x_m));
  EXPECT_FALSE(kf.update_heading(NAN));
}
