// SPDX-License-Identifier: MIT
#include "rover/estimation/ekf.h"
#include "rover/math/angle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "estimation/noise.h"

using rover::estimation::Ekf;
using rover::estimation::Pose;
using rover::math::angle_diff_rad;
using rover::math::kPi;
using rover::math::Mat;
using rover::math::Mat3;
using rover_test::Noise;

namespace {

Pose make_pose(float x, float y, float yaw) {
  Pose p;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw;
  return p;
}

bool symmetric_pd(const Mat3& g) {
  for (uint8_t r = 0; r < 3; ++r)
    for (uint8_t c = 0; c < 3; ++c)
      if (g(r, c) != g(c, r)) return false;
  Mat3 l;
  return rover::math::cholesky(g, &l);
}

struct Truth {
  double v, w, yaw0;
  double yaw(double t) const { return yaw0 + w * t; }
  double x(double t) const { return std::fabs(w) < 1e-12 ? v * t * std::cos(yaw0) : v / w * (std::sin(yaw(t)) - std::sin(yaw0)); }
  double y(double t) const { return std::fabs(w) < 1e-12 ? v * t * std::sin(yaw0) : -v / w * (std::cos(yaw(t)) - std::cos(yaw0)); }
};

struct RunResult {
  float final_pos_err_m;
  float mean_late_pos_err_m;
  float final_yaw_err_rad;
  float max_late_yaw_err_rad;
  bool always_spd;
};

// Odometry at 10 Hz (speed and gyro noisy, gyro with a small bias), optional compass at 10 Hz and
// GPS at 1 Hz, both noisy.
RunResult drive(Ekf* ekf, const Truth& truth, float duration_s, bool use_gps, bool use_compass, Noise* noise) {
  constexpr float kDt = 0.1f;
  RunResult r{0.0f, 0.0f, 0.0f, 0.0f, true};
  const int n = static_cast<int>(duration_s / kDt + 0.5f);
  double late_sum = 0.0;
  int late_n = 0;
  for (int i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) * static_cast<double>(kDt);
    ekf->predict(static_cast<float>(truth.v) + noise->gauss(0.03f), static_cast<float>(truth.w) + 0.002f + noise->gauss(0.01f), kDt);
    r.always_spd = r.always_spd && symmetric_pd(ekf->covariance());
    if (use_compass) {
      ekf->update_heading(rover::math::wrap_angle_rad(static_cast<float>(truth.yaw(t)) + noise->gauss(0.05f)), 0.05f);
      r.always_spd = r.always_spd && symmetric_pd(ekf->covariance());
    }
    if (use_gps && i % 10 == 0) {
      ekf->update_gps(static_cast<float>(truth.x(t)) + noise->gauss(2.0f), static_cast<float>(truth.y(t)) + noise->gauss(2.0f), 2.0f);
      r.always_spd = r.always_spd && symmetric_pd(ekf->covariance());
    }
    const Pose p = ekf->pose();
    r.final_pos_err_m = static_cast<float>(std::hypot(static_cast<double>(p.x_m) - truth.x(t), static_cast<double>(p.y_m) - truth.y(t)));
    r.final_yaw_err_rad = std::fabs(angle_diff_rad(p.yaw_rad, static_cast<float>(truth.yaw(t))));
    if (i > n / 2) {
      late_sum += static_cast<double>(r.final_pos_err_m);
      ++late_n;
      r.max_late_yaw_err_rad = std::max(r.max_late_yaw_err_rad, r.final_yaw_err_rad);
    }
  }
  r.mean_late_pos_err_m = static_cast<float>(late_sum / late_n);
  return r;
}

// Mean prediction of the filter from a given state (to differentiate it numerically).
Mat<3, 1> predicted_mean(float x, float y, float yaw, float v, float w, float t) {
  Ekf e(Ekf::default_params(), make_pose(x, y, yaw));
  e.predict(v, w, t);
  Mat<3, 1> m;
  m(0, 0) = e.pose().x_m;
  m(1, 0) = e.pose().y_m;
  m(2, 0) = e.pose().yaw_rad;
  return m;
}

Ekf fresh(float sigma_m, float sigma_yaw, float yaw = 0.0f) {
  Ekf e(Ekf::default_params(), make_pose(0.0f, 0.0f, yaw));
  e.reset(make_pose(0.0f, 0.0f, yaw), sigma_m, sigma_yaw);
  return e;
}

}  // namespace

TEST(Ekf, PredictMeanIsTheMidpointModel) {
  Ekf e(Ekf::default_params(), make_pose(1.0f, 2.0f, 0.5f));
  e.predict(0.7f, 1.0f, 0.5f);
  const float phi_m = 0.5f + 0.25f;
  EXPECT_NEAR(e.pose().x_m, 1.0f + 0.35f * std::cos(phi_m), 1e-6f);
  EXPECT_NEAR(e.pose().y_m, 2.0f + 0.35f * std::sin(phi_m), 1e-6f);
  EXPECT_NEAR(e.pose().yaw_rad, 1.0f, 1e-6f);
  Ekf s(Ekf::seed_params(), make_pose(1.0f, 2.0f, 0.5f));
  s.predict(0.7f, 1.0f, 0.5f);
  EXPECT_NEAR(s.pose().x_m, 1.0f + 0.35f * std::cos(0.5f), 1e-6f);  // Euler
}

TEST(Ekf, CovariancePropagationUsesTheTrueJacobians) {
  // Gamma- must equal A Gamma A^T + G Q G^T + floor with A, G the derivatives of the filter's own
  // mean prediction; here A and G come from central differences, not from the formulas.
  const float x = 0.3f, y = -0.2f, yaw = 2.8f, v = 0.6f, w = -0.9f, t = 0.5f;
  Ekf e(Ekf::default_params(), make_pose(x, y, yaw));
  e.reset(make_pose(x, y, yaw), 0.4f, 0.2f);
  e.predict(0.5f, 0.3f, 0.2f);  // build up some correlation first
  const Mat3 g0 = e.covariance();
  const Pose p0 = e.pose();
  e.predict(v, w, t);

  const float d = 1e-3f;
  Mat3 a;
  Mat<3, 2> g;
  for (uint8_t j = 0; j < 3; ++j) {
    float s[3] = {p0.x_m, p0.y_m, p0.yaw_rad};
    s[j] += d;
    const Mat<3, 1> hi = predicted_mean(s[0], s[1], s[2], v, w, t);
    s[j] -= 2.0f * d;
    const Mat<3, 1> lo = predicted_mean(s[0], s[1], s[2], v, w, t);
    for (uint8_t i = 0; i < 3; ++i) a(i, j) = (i == 2 ? angle_diff_rad(hi(i, 0), lo(i, 0)) : hi(i, 0) - lo(i, 0)) / (2.0f * d);
  }
  for (uint8_t j = 0; j < 2; ++j) {
    const float dv = j == 0 ? d : 0.0f, dw = j == 1 ? d : 0.0f;
    const Mat<3, 1> hi = predicted_mean(p0.x_m, p0.y_m, p0.yaw_rad, v + dv, w + dw, t);
    const Mat<3, 1> lo = predicted_mean(p0.x_m, p0.y_m, p0.yaw_rad, v - dv, w - dw, t);
    for (uint8_t i = 0; i < 3; ++i) g(i, j) = (i == 2 ? angle_diff_rad(hi(i, 0), lo(i, 0)) : hi(i, 0) - lo(i, 0)) / (2.0f * d);
  }
  const Ekf::Params& pr = e.params();
  rover::math::Mat2 q = rover::math::Mat2::zeros();
  q(0, 0) = pr.sigma_v_m_s * pr.sigma_v_m_s;
  q(1, 1) = pr.sigma_gyro_rad_s * pr.sigma_gyro_rad_s;
  Mat3 expected = a * g0 * a.transpose() + g * q * g.transpose();
  expected(0, 0) += pr.q_pos_m2_s * t;
  expected(1, 1) += pr.q_pos_m2_s * t;
  expected(2, 2) += pr.q_yaw_rad2_s * t;
  for (uint8_t r = 0; r < 3; ++r)
    for (uint8_t c = 0; c < 3; ++c) EXPECT_NEAR(e.covariance()(r, c), expected(r, c), 2e-4f) << int(r) << "," << int(c);
  // The heading column of A is non-trivial at these values, so the test has teeth.
  EXPECT_GT(std::fabs(a(0, 2)), 0.1f);
}

TEST(Ekf, ConvergesOnACircleWithGpsAndCompass) {
  Ekf ekf(Ekf::default_params(), make_pose(3.0f, -2.0f, 0.3f));  // 3.6 m and 0.3 rad off
  Noise noise(21);
  const RunResult r = drive(&ekf, Truth{0.5, 0.2, 0.0}, 150.0f, true, true, &noise);
  EXPECT_TRUE(r.always_spd);
  EXPECT_LT(r.mean_late_pos_err_m, 0.8f);
  EXPECT_LT(r.final_pos_err_m, 1.5f);
  EXPECT_LT(r.max_late_yaw_err_rad, rover::math::deg_to_rad(3.0f));
  EXPECT_LE(ekf.status().gps_rejected, 8u);  // 150 fixes at a 1 % gate
  EXPECT_GE(ekf.status().gps_accepted, 142u);
}

TEST(Ekf, ConvergesOnAStraightLineWithGpsOnlyAndLearnsTheHeading) {
  // No compass: the heading is observable only through the GPS track and the cross-covariance.
  Ekf ekf(Ekf::default_params(), make_pose(2.0f, 2.0f, 0.4f));
  Noise noise(22);
  const RunResult r = drive(&ekf, Truth{0.5, 0.0, 0.0}, 150.0f, true, false, &noise);
  EXPECT_TRUE(r.always_spd);
  // From 23 deg off (sigma 0.5 rad) to a few degrees; the filter's own sigma ends near 2.6 deg.
  EXPECT_LT(r.mean_late_pos_err_m, 1.8f);
  EXPECT_LT(r.final_yaw_err_rad, rover::math::deg_to_rad(10.0f));
  EXPECT_LT(ekf.covariance()(2, 2), 0.005f);
}

TEST(Ekf, CompassOnlyKeepsTheHeadingAndDeadReckons) {
  Ekf ekf(Ekf::default_params(), make_pose(0.0f, 0.0f, 0.0f));
  Noise noise(23);
  const RunResult r = drive(&ekf, Truth{0.4, 0.3, 0.0}, 60.0f, false, true, &noise);
  EXPECT_TRUE(r.always_spd);
  EXPECT_LT(r.max_late_yaw_err_rad, rover::math::deg_to_rad(4.0f));
  EXPECT_LT(r.final_pos_err_m, 1.0f);  // 24 m of odometry
  EXPECT_GT(ekf.covariance()(0, 0), 0.0f);
}

TEST(Ekf, GateRejectsA20mGpsJumpAndAcceptsNormalFixes) {
  Ekf ekf(Ekf::default_params(), make_pose(0.0f, 0.0f, 0.0f));
  Noise noise(24);
  drive(&ekf, Truth{0.3, 0.0, 0.0}, 60.0f, true, true, &noise);
  EXPECT_LE(ekf.status().gps_rejected, 4u);  // 60 fixes at a 1 % gate: 0.6 expected
  EXPECT_GE(ekf.status().gps_accepted, 56u);
  const Pose before = ekf.pose();
  const uint32_t rejected = ekf.status().gps_rejected;
  EXPECT_FALSE(ekf.update_gps(before.x_m + 12.0f, before.y_m + 16.0f, 2.0f));  // 20 m away
  EXPECT_GT(ekf.last_innovation_chi2(), 9.21f);
  EXPECT_EQ(ekf.status().gps_rejected, rejected + 1u);
  EXPECT_FLOAT_EQ(ekf.pose().x_m, before.x_m);
  EXPECT_TRUE(ekf.update_gps(before.x_m + 1.0f, before.y_m, 2.0f));
}

TEST(Ekf, GateRejectsADisturbedCompass) {
  Ekf ekf = fresh(1.0f, 0.05f, 0.0f);
  EXPECT_FALSE(ekf.update_heading(rover::math::deg_to_rad(60.0f), 0.05f));
  EXPECT_FLOAT_EQ(ekf.pose().yaw_rad, 0.0f);
  EXPECT_EQ(ekf.status().heading_rejected, 1u);
  EXPECT_TRUE(ekf.update_heading(0.05f, 0.05f));
}

TEST(Ekf, GateThresholdsAreChiSquare99PerDimension) {
  // Set S = identity (position) or 0.02 (heading) so d^2 is the squared innovation we choose.
  const float sp = std::sqrt(0.5f);
  {  // dim 1, x row only: 6.63
    const float sig[3] = {sp, sp, 1.0f};
    Ekf a = fresh(sp, 0.1f);
    const float y_in[3] = {std::sqrt(6.5f), 0.0f, 0.0f};
    EXPECT_EQ(a.update(Ekf::kRowX, y_in, sig), Ekf::UpdateResult::kAccepted);
    Ekf b = fresh(sp, 0.1f);
    const float y_out[3] = {std::sqrt(6.8f), 0.0f, 0.0f};
    EXPECT_EQ(b.update(Ekf::kRowX, y_out, sig), Ekf::UpdateResult::kRejected);
  }
  {  // dim 1, heading: 6.63 with S = 0.02
    Ekf a = fresh(1.0f, 0.1f);
    EXPECT_TRUE(a.update_heading(std::sqrt(6.5f * 0.02f), 0.1f));
    EXPECT_NEAR(a.last_innovation_chi2(), 6.5f, 1e-3f);
    Ekf b = fresh(1.0f, 0.1f);
    EXPECT_FALSE(b.update_heading(std::sqrt(6.8f * 0.02f), 0.1f));
  }
  {  // dim 2, GPS: 9.21
    Ekf a = fresh(sp, 0.1f);
    EXPECT_TRUE(a.update_gps(2.1f, 2.1f, sp));  // d^2 = 8.82
    Ekf b = fresh(sp, 0.1f);
    EXPECT_FALSE(b.update_gps(2.2f, 2.2f, sp));  // d^2 = 9.68
  }
  {  // dim 3, all rows: 11.34
    const float sig[3] = {sp, sp, sp};
    Ekf a = fresh(sp, sp);
    const float y_in[3] = {2.0f, 2.0f, std::sqrt(3.2f)};  // 11.2
    EXPECT_EQ(a.update(Ekf::kRowsAll, y_in, sig), Ekf::UpdateResult::kAccepted);
    Ekf b = fresh(sp, sp);
    const float y_out[3] = {2.0f, 2.0f, std::sqrt(3.5f)};  // 11.5
    EXPECT_EQ(b.update(Ekf::kRowsAll, y_out, sig), Ekf::UpdateResult::kRejected);
    EXPECT_EQ(b.status().gps_rejected, 1u);
    EXPECT_EQ(b.status().heading_rejected, 1u);
  }
}

TEST(Ekf, HeadingInnovationWrapsAtPlusMinusPi) {
  // Estimate just below +pi, compass just above -pi: the innovation is +0.1 rad, not -6.18.
  Ekf a = fresh(1.0f, 0.1f, kPi - 0.05f);
  EXPECT_TRUE(a.update_heading(-kPi + 0.05f, 0.1f));
  EXPECT_NEAR(a.last_innovation_chi2(), 0.01f / 0.02f, 1e-3f);
  EXPECT_NEAR(angle_diff_rad(a.pose().yaw_rad, kPi), 0.0f, 1e-5f);  // K = 1/2: lands on the seam
  // The other way: the corrected heading crosses the seam and is re-wrapped.
  Ekf b = fresh(1.0f, 0.1f, -kPi + 0.02f);
  EXPECT_TRUE(b.update_heading(kPi - 0.04f, 0.1f));  // innovation -0.06
  EXPECT_NEAR(b.pose().yaw_rad, kPi - 0.01f, 1e-5f);
  EXPECT_LE(b.pose().yaw_rad, kPi);
  EXPECT_GT(b.pose().yaw_rad, -kPi);
}

TEST(Ekf, PredictWrapsTheHeading) {
  Ekf e(Ekf::default_params(), make_pose(0.0f, 0.0f, 3.0f));
  e.predict(0.0f, 1.0f, 0.5f);
  EXPECT_NEAR(e.pose().yaw_rad, 3.5f - rover::math::kTwoPi, 1e-5f);
}

TEST(Ekf, JosephUpdateMatchesTheTextbookGainOnADiagonalCase) {
  Ekf e = fresh(2.0f, 0.1f);  // Gamma = diag(4, 4, 0.01)
  EXPECT_TRUE(e.update_gps(1.0f, -1.0f, 1.0f));  // K = 4/5 per axis
  EXPECT_NEAR(e.pose().x_m, 0.8f, 1e-5f);
  EXPECT_NEAR(e.pose().y_m, -0.8f, 1e-5f);
  EXPECT_NEAR(e.covariance()(0, 0), 0.8f, 1e-5f);
  EXPECT_NEAR(e.covariance()(2, 2), 0.01f, 1e-7f);
  EXPECT_FLOAT_EQ(e.pose().yaw_rad, 0.0f);
}

TEST(Ekf, SingleRowUpdateLeavesUncorrelatedStatesAlone) {
  Ekf e = fresh(1.0f, 0.1f);
  const float y[3] = {0.5f, 99.0f, 99.0f};  // unselected entries ignored
  const float s[3] = {1.0f, 1.0f, 1.0f};
  EXPECT_EQ(e.update(Ekf::kRowX, y, s), Ekf::UpdateResult::kAccepted);
  EXPECT_NEAR(e.pose().x_m, 0.25f, 1e-6f);
  EXPECT_FLOAT_EQ(e.pose().y_m, 0.0f);
  EXPECT_FLOAT_EQ(e.covariance()(1, 1), 1.0f);
  EXPECT_NEAR(e.covariance()(0, 0), 0.5f, 1e-6f);
}

TEST(Ekf, ReinitialisesPositionAfterALongRunOfRejections) {
  Ekf e = fresh(0.5f, 0.1f);
  EXPECT_FALSE(e.update_gps(30.0f, -5.0f, 2.0f));
  for (int s = 1; s < 10; ++s) {
    for (int i = 0; i < 10; ++i) e.predict(0.0f, 0.0f, 0.1f);
    EXPECT_FALSE(e.update_gps(30.0f, -5.0f, 2.0f)) << "at " << s << " s";
  }
  for (int i = 0; i < 10; ++i) e.predict(0.0f, 0.0f, 0.1f);
  const float yaw_var = e.covariance()(2, 2);
  EXPECT_TRUE(e.update_gps(30.0f, -5.0f, 2.0f));
  EXPECT_FLOAT_EQ(e.pose().x_m, 30.0f);
  EXPECT_FLOAT_EQ(e.pose().y_m, -5.0f);
  EXPECT_FLOAT_EQ(e.covariance()(0, 0), 4.0f);
  EXPECT_FLOAT_EQ(e.covariance()(0, 1), 0.0f);
  EXPECT_FLOAT_EQ(e.covariance()(2, 2), yaw_var);  // heading untouched
  EXPECT_EQ(e.status().gps_resets, 1u);
  EXPECT_EQ(e.status().heading_resets, 0u);
  EXPECT_TRUE(symmetric_pd(e.covariance()));
  EXPECT_TRUE(e.update_gps(30.5f, -5.0f, 2.0f));
}

TEST(Ekf, CompassDisturbanceShorterThanTheResetTimeIsCoasted) {
  // A 50 Hz compass 60 deg off for 3 s: 150 rejections, no reset, heading kept.
  Ekf e = fresh(1.0f, 0.1f, 0.2f);
  for (int i = 0; i < 150; ++i) {
    e.predict(0.0f, 0.0f, 0.02f);
    EXPECT_FALSE(e.update_heading(0.2f + rover::math::deg_to_rad(60.0f), 0.05f));
  }
  EXPECT_EQ(e.status().heading_resets, 0u);
  EXPECT_NEAR(e.pose().yaw_rad, 0.2f, 1e-6f);
  // The same offset for longer than heading_reset_after_s: the compass was right after all.
  for (int i = 0; i < 150; ++i) {
    e.predict(0.0f, 0.0f, 0.02f);
    e.update_heading(0.2f + rover::math::deg_to_rad(60.0f), 0.05f);
  }
  EXPECT_EQ(e.status().heading_resets, 1u);
  EXPECT_NEAR(e.pose().yaw_rad, 0.2f + rover::math::deg_to_rad(60.0f), 1e-2f);
  EXPECT_TRUE(symmetric_pd(e.covariance()));
}

TEST(Ekf, SeedVariantAcceptsTheJump) {
  Ekf e(Ekf::seed_params(), make_pose(0.0f, 0.0f, 0.0f));
  e.reset(make_pose(0.0f, 0.0f, 0.0f), 1.0f, 0.1f);
  EXPECT_TRUE(e.update_gps(20.0f, 0.0f, 2.0f));
  EXPECT_GT(e.pose().x_m, 3.0f);
  EXPECT_EQ(e.status().gps_rejected, 0u);
}

TEST(Ekf, StaysPositiveDefiniteUnderManyPreciseUpdates) {
  // Very precise, repeated measurements drive Gamma towards singular; Joseph form keeps it PD.
  Ekf e = fresh(1.0f, 0.5f);
  for (int i = 0; i < 2000; ++i) {
    e.predict(0.5f, 0.1f, 0.02f);
    const Pose p = e.pose();
    e.update_gps(p.x_m, p.y_m, 0.001f);
    e.update_heading(p.yaw_rad, 0.0001f);
    ASSERT_TRUE(symmetric_pd(e.covariance())) << "step " << i;
  }
}

TEST(Ekf, InvalidMeasurementsAreRefused) {
  Ekf e;
  const float y[3] = {NAN, 0.0f, 0.0f};
  const float s[3] = {1.0f, 1.0f, 1.0f};
  EXPECT_EQ(e.update(Ekf::kRowsGps, y, s), Ekf::UpdateResult::kInvalid);
  EXPECT_EQ(e.update(0, y, s), Ekf::UpdateResult::kInvalid);
  const float y_ok[3] = {0.0f, 0.0f, 0.0f};
  const float s_bad[3] = {1.0f, -1.0f, 1.0f};
  EXPECT_EQ(e.update(Ekf::kRowsGps, y_ok, s_bad), Ekf::UpdateResult::kInvalid);
  EXPECT_FALSE(e.update_heading(INFINITY));
  e.predict(NAN, 0.0f, 0.1f);
  e.predict(0.1f, 0.0f, -1.0f);
  EXPECT_FLOAT_EQ(e.pose().x_m, 0.0f);
  EXPECT_TRUE(symmetric_pd(e.covariance()));
  EXPECT_EQ(e.status().gps_rejected, 2u);
  EXPECT_EQ(e.status().heading_rejected, 1u);
}

TEST(Ekf, DeferredCovarianceEqualsPropagatingAtOnce) {
  // settle() runs the propagation later; covariance() and every update settle first, so the
  // filter is bit-for-bit the same whether a caller settles in between or not.
  Ekf a(Ekf::default_params(), make_pose(0.3f, -0.2f, 2.9f));
  Ekf b = a;
  Noise noise(7);
  for (int k = 0; k < 200; ++k) {
    const float v = 0.3f + noise.gauss(0.1f), w = 0.8f;
    a.predict(v, w, 0.02f);
    b.predict(v, w, 0.02f);
    EXPECT_TRUE(a.unsettled());
    a.settle();
    EXPECT_FALSE(a.unsettled());
    if (k % 3 == 0) {
      const float yaw = a.pose().yaw_rad + noise.gauss(0.05f);
      a.update_heading(yaw);
      b.update_heading(yaw);
    }
    if (k % 50 == 49) {
      a.update_gps(a.pose().x_m + 1.0f, a.pose().y_m, 2.0f);
      b.update_gps(b.pose().x_m + 1.0f, b.pose().y_m, 2.0f);
    }
  }
  for (uint8_t r = 0; r < 3; ++r) {
    for (uint8_t c = 0; c < 3; ++c) EXPECT_EQ(a.covariance()(r, c), b.covariance()(r, c)) << int(r) << "," << int(c);
  }
  EXPECT_EQ(a.pose().x_m, b.pose().x_m);
  EXPECT_EQ(a.pose().yaw_rad, b.pose().yaw_rad);
  EXPECT_TRUE(symmetric_pd(b.covariance()));
}

TEST(Ekf, HeadingCosSinAfterPredictMatchesTheHeading) {
  Ekf e(Ekf::default_params(), make_pose(0.0f, 0.0f, 3.1f));
  float c = 0.0f, s = 0.0f;
  EXPECT_FALSE(e.heading_cos_sin(&c, &s));  // nothing predicted yet
  for (int k = 0; k < 100; ++k) {
    e.predict(0.4f, -1.5f, 0.02f);  // crosses +-pi
    ASSERT_TRUE(e.heading_cos_sin(&c, &s));
    EXPECT_NEAR(c, std::cos(e.pose().yaw_rad), 2e-6f);
    EXPECT_NEAR(s, std::sin(e.pose().yaw_rad), 2e-6f);
  }
  e.update_heading(1.0f);  // moves the heading: the caller must compute them
  EXPECT_FALSE(e.heading_cos_sin(&c, &s));
  e.predict(0.4f, 100.0f, 0.02f);  // too large a turn for the short series
  EXPECT_FALSE(e.heading_cos_sin(&c, &s));
}
