// SPDX-License-Identifier: MIT
#include "rover/estimation/gps_locator.h"
#include "rover/math/angle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimation/noise.h"

using rover::estimation::GpsLocator;
using rover::estimation::Pose;
using rover_test::Noise;

namespace {

Pose make_pose(float x, float y, float yaw) {
  Pose p;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw;
  return p;
}

// Straight run East at v_true for duration_s with GPS at 1 Hz; odometry reports v_odo (a scale error
// when different). Returns the final position error.
float straight_run(GpsLocator* loc, float v_true, float v_odo, float duration_s, float sigma_gps, Noise* noise) {
  constexpr float kDt = 0.1f;
  const int n = static_cast<int>(duration_s / kDt + 0.5f);
  float err = 0.0f;
  for (int i = 1; i <= n; ++i) {
    loc->predict(v_odo, 0.0f, kDt);
    const float x_true = v_true * static_cast<float>(i) * kDt;
    if (i % 10 == 0) loc->update_gps(x_true + noise->gauss(sigma_gps), noise->gauss(sigma_gps));
    err = std::hypot(loc->pose().x_m - x_true, loc->pose().y_m);
  }
  return err;
}

}  // namespace

TEST(GpsLocator, BeforeTheFirstFixItIsDeadReckoning) {
  GpsLocator loc(GpsLocator::default_params(), make_pose(1.0f, 2.0f, 0.0f));
  for (int i = 0; i < 10; ++i) loc.predict(0.5f, 0.0f, 0.2f);
  EXPECT_NEAR(loc.pose().x_m, 2.0f, 1e-5f);
  EXPECT_FLOAT_EQ(loc.pose().y_m, 2.0f);
  EXPECT_EQ(loc.samples(), 0u);
}

TEST(GpsLocator, SeedStartEstimateIsTheMeanOfTranslatedFixes) {
  // The seed's principle: s_k = p_k - d_k samples the start; p_hat = mean(s) + d_n.
  GpsLocator loc(GpsLocator::seed_params());
  const float fixes[5][2] = {{2.45f, -2.66f}, {1.0f, 0.5f}, {-0.5f, 0.2f}, {0.3f, -1.1f}, {0.9f, 0.4f}};
  double sx = 0.0, sy = 0.0;
  for (int k = 0; k < 5; ++k) {
    loc.predict(0.5f, 0.0f, 1.0f);  // 0.5 m East per second
    const float d = 0.5f * static_cast<float>(k + 1);
    EXPECT_TRUE(loc.update_gps(d + fixes[k][0], fixes[k][1]));
    sx += static_cast<double>(fixes[k][0]);
    sy += static_cast<double>(fixes[k][1]);
  }
  EXPECT_NEAR(loc.start_x_m(), static_cast<float>(sx / 5.0), 1e-5f);
  EXPECT_NEAR(loc.start_y_m(), static_cast<float>(sy / 5.0), 1e-5f);
  EXPECT_NEAR(loc.pose().x_m, static_cast<float>(sx / 5.0) + 2.5f, 1e-5f);
  EXPECT_EQ(loc.samples(), 5u);
}

TEST(GpsLocator, SeedConvergesWhenStationary) {
  // The report's stationary test: the locator settles on the mean of the noise.
  GpsLocator loc(GpsLocator::seed_params());
  Noise noise(31);
  for (int k = 0; k < 740; ++k) loc.update_gps(noise.gauss(2.0f), noise.gauss(2.0f));
  EXPECT_LT(std::hypot(loc.pose().x_m, loc.pose().y_m), 0.3f);
}

TEST(GpsLocator, DefaultEqualsSeedWhileTheWindowFills) {
  GpsLocator seed(GpsLocator::seed_params());
  GpsLocator def(GpsLocator::default_params());
  Noise noise(32);
  for (int k = 0; k < 100; ++k) {  // noise well inside the 8 m gate
    const float x = noise.gauss(1.0f), y = noise.gauss(1.0f);
    seed.update_gps(x, y);
    def.update_gps(x, y);
  }
  EXPECT_FLOAT_EQ(def.start_x_m(), seed.start_x_m());
  EXPECT_FLOAT_EQ(def.start_y_m(), seed.start_y_m());
}

TEST(GpsLocator, SeedSwallowsAJumpDefaultRejectsIt) {
  GpsLocator seed(GpsLocator::seed_params());
  GpsLocator def(GpsLocator::default_params());
  Noise noise(33);
  for (int k = 0; k < 20; ++k) {
    const float x = noise.gauss(1.0f), y = noise.gauss(1.0f);
    seed.update_gps(x, y);
    def.update_gps(x, y);
  }
  const float seed_before = seed.pose().x_m, def_before = def.pose().x_m;
  EXPECT_TRUE(seed.update_gps(20.0f, 0.0f));
  EXPECT_FALSE(def.update_gps(20.0f, 0.0f));
  EXPECT_NEAR(seed.pose().x_m - seed_before, (20.0f - seed_before) / 21.0f, 1e-4f);  // one sample in 21
  EXPECT_FLOAT_EQ(def.pose().x_m, def_before);
  EXPECT_EQ(def.status().gps_rejected, 1u);
}

TEST(GpsLocator, DefaultTracksOdometryDriftTheSeedDoesNot) {
  // Odometry 5 % long (wheel radius error) over 10 minutes at 0.3 m/s: the seed's all-time mean
  // averages the growing drift into the start estimate and ends about 0.025 L off; the fading
  // mean follows it with a lag of about one window.
  GpsLocator seed(GpsLocator::seed_params());
  GpsLocator def(GpsLocator::default_params());
  Noise n1(34), n2(34);
  const float e_seed = straight_run(&seed, 0.3f, 0.315f, 600.0f, 2.0f, &n1);
  const float e_def = straight_run(&def, 0.3f, 0.315f, 600.0f, 2.0f, &n2);
  EXPECT_GT(e_seed, 3.5f);
  EXPECT_LT(e_def, 0.5f * e_seed);
  EXPECT_LT(e_def, 2.5f);
}

TEST(GpsLocator, AccurateOdometryGivesAccuratePoseWhileDriving) {
  GpsLocator def(GpsLocator::default_params());
  Noise noise(35);
  EXPECT_LT(straight_run(&def, 0.5f, 0.5f, 300.0f, 2.0f, &noise), 0.6f);
}

TEST(GpsLocator, ReacquiresAfterAConsistentOffset) {
  GpsLocator::Params p;
  GpsLocator loc(p);
  Noise noise(36);
  for (int k = 0; k < 30; ++k) loc.update_gps(noise.gauss(1.0f), noise.gauss(1.0f));
  // We were wrong by 25 m (e.g. a bad first fix and a stale mean): the fixes keep agreeing.
  int rejected = 0;
  for (int k = 0; k < 40; ++k) {
    if (!loc.update_gps(25.0f + noise.gauss(1.0f), noise.gauss(1.0f))) ++rejected;
  }
  EXPECT_EQ(rejected, p.reacquire_after - 1);
  EXPECT_EQ(loc.status().gps_resets, 1u);
  EXPECT_NEAR(loc.pose().x_m, 25.0f, 1.0f);
}

TEST(GpsLocator, HeadingFromFusionSteersTheOdometry) {
  GpsLocator loc;
  EXPECT_TRUE(loc.update_heading(rover::math::kPi / 2.0f));
  loc.predict(1.0f, 0.0f, 2.0f);
  EXPECT_NEAR(loc.displacement_x_m(), 0.0f, 1e-6f);
  EXPECT_NEAR(loc.displacement_y_m(), 2.0f, 1e-6f);
  EXPECT_FALSE(loc.update_heading(NAN));
}

TEST(GpsLocator, BadFixesAreRefused) {
  GpsLocator loc;
  EXPECT_FALSE(loc.update_gps(NAN, 0.0f));
  EXPECT_FALSE(loc.update_gps(0.0f, INFINITY));
  EXPECT_EQ(loc.samples(), 0u);
  EXPECT_EQ(loc.status().gps_rejected, 2u);
  loc.predict(NAN, 0.0f, 1.0f);
  EXPECT_FLOAT_EQ(loc.pose().x_m, 0.0f);
}
