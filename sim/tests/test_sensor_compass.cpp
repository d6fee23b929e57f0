// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>

#include "rover/math/angle.h"
#include "rover/sensing/compass.h"
#include "sim/sensors/sensor_suite.h"
#include "sim/tests/sensor_test_util.h"

using rover::app::SensorInputs;
using rover::sensing::Compass;
using rover::sensing::CompassParams;
using rover::sensing::MagAxis;
using rover::sim::PlantState;
using rover::sim::SensorNoise;
using rover::sim::SensorSuite;
using rover::sim::World;
using rover::sim::testing::quiet_noise;

namespace {
constexpr double kPi = 3.14159265358979323846;

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// One compass sample of the suite at a pose.
bool mag_at(SensorSuite* suite, uint64_t t_us, double x, double y, double yaw, SensorInputs* in) {
  PlantState s;
  s.x_m = x;
  s.y_m = y;
  s.yaw_rad = yaw;
  suite->sample(t_us, s, 0, 0, false, 0, in);
  return in->compass_fresh;
}

// Feed compass samples over a full turn and compare the firmware's yaw with the truth.
double worst_yaw_error(const SensorNoise& n, const CompassParams& p, uint64_t seed, const World& world = World()) {
  SensorSuite suite(world, n, {}, seed);
  Compass compass(p);
  SensorInputs in;
  double worst = 0;
  int samples = 0;
  for (uint64_t k = 0; k <= 20000; ++k) {
    const double yaw = wrap(2 * kPi * static_cast<double>(k) / 20000.0 - kPi + 0.001);
    if (!mag_at(&suite, k * 1000, 0, 0, yaw, &in)) continue;
    const auto& r = compass.update(in.mag_x_raw, in.mag_y_raw, in.mag_z_raw);
    EXPECT_TRUE(r.valid);
    EXPECT_FALSE(r.disturbed);
    worst = std::max(worst, std::fabs(wrap(static_cast<double>(r.yaw_rad) - yaw)));
    ++samples;
  }
  EXPECT_EQ(samples, 300);  // 15 Hz over 20 s (66667 us period)
  return worst;
}
}  // namespace

TEST(SensorCompass, FirmwareRecoversTheTruthYawFromIdealRaw) {
  // Quantisation only: 1 LSB over 19.7 uT x 10.9 LSB/uT ~ 0.005 rad.
  EXPECT_LT(worst_yaw_error(quiet_noise(), CompassParams(), 1), 0.006);
}

TEST(SensorCompass, FirmwareRecoversTheTruthYawWithinNoise) {
  // 0.2 uT per axis over a 19.7 uT field: sigma ~ 0.01 rad; allow 4.5 sigma over 300 samples.
  EXPECT_LT(worst_yaw_error(SensorNoise(), CompassParams(), 2), 0.045);
}

TEST(SensorCompass, RawMatchesTheExpectedFieldAndAxes) {
  World world;
  SensorSuite suite(world, quiet_noise(), {}, 1);
  SensorInputs in;
  // Facing magnetic north: yaw = pi/2 - D; the whole horizontal field on +X (forward), up on Z.
  const double D = -0.0261799;
  ASSERT_TRUE(mag_at(&suite, 0, 0, 0, kPi / 2 - D, &in));
  EXPECT_NEAR(in.mag_x_raw, 19.7 * 10.9, 1.0);
  EXPECT_NEAR(in.mag_y_raw, 0, 1.0);
  EXPECT_NEAR(in.mag_z_raw, -44.0 * 10.9, 1.0);
  // Facing magnetic east: north is to the left (+Y).
  SensorSuite s2(world, quiet_noise(), {}, 1);
  ASSERT_TRUE(mag_at(&s2, 0, 0, 0, -D, &in));
  EXPECT_NEAR(in.mag_x_raw, 0, 1.0);
  EXPECT_NEAR(in.mag_y_raw, 19.7 * 10.9, 1.0);
  Compass c;
  const auto& r = c.update(in.mag_x_raw, in.mag_y_raw, in.mag_z_raw);
  EXPECT_NEAR(static_cast<double>(r.horizontal_ut), 19.7, 0.1);
  EXPECT_NEAR(static_cast<double>(r.heading_rad), kPi / 2, 0.01);  // clockwise from north: east
}

TEST(SensorCompass, OtherAxisMappingAndGainRoundTrip) {
  SensorNoise n = quiet_noise();
  n.mag_forward_axis = MagAxis::kMinusY;
  n.mag_left_axis = MagAxis::kPlusX;
  n.mag_up_axis = MagAxis::kMinusZ;
  n.compass_lsb_per_ut = 30.0;  // QMC5883L at 8 G
  n.mag_adc_min = -32768;
  n.mag_adc_max = 32767;
  CompassParams p;
  p.forward_axis = MagAxis::kMinusY;
  p.left_axis = MagAxis::kPlusX;
  p.up_axis = MagAxis::kMinusZ;
  p.lsb_per_ut = 30.0f;
  EXPECT_LT(worst_yaw_error(n, p, 3), 0.003);
}

TEST(SensorCompass, DeclinationIsApplied) {
  SensorNoise n = quiet_noise();
  n.declination_rad = 0.2;
  CompassParams p;
  p.declination_rad = 0.2f;
  EXPECT_LT(worst_yaw_error(n, p, 4), 0.006);
  // A firmware that ignores the declination is off by exactly it.
  World world;
  SensorSuite suite(world, n, {}, 4);
  SensorInputs in;
  ASSERT_TRUE(mag_at(&suite, 0, 0, 0, 1.0, &in));
  CompassParams nodecl;
  nodecl.declination_rad = 0.0f;
  Compass c(nodecl);
  EXPECT_NEAR(wrap(static_cast<double>(c.update(in.mag_x_raw, in.mag_y_raw, in.mag_z_raw).yaw_rad) - 1.0), 0.2, 0.006);
}

TEST(SensorCompass, HardIronOffsetIsRemovedByTheCalibration) {
  SensorNoise n = quiet_noise();
  n.hard_iron_forward_ut = 8.0;
  n.hard_iron_left_ut = -5.0;
  CompassParams p;
  p.hard_iron_forward_lsb = 8.0f * 10.9f;
  p.hard_iron_left_lsb = -5.0f * 10.9f;
  EXPECT_LT(worst_yaw_error(n, p, 5), 0.006);
}

TEST(SensorCompass, MagneticRegionDeflectsAndScales) {
  World world;
  world.magnetic.push_back({5.0, 0.0, 1.0, 0.3});
  world.magnetic.push_back({-5.0, 0.0, 1.0, 0.0, 2.0});
  SensorSuite suite(world, quiet_noise(), {}, 6);
  SensorInputs in;
  Compass c;
  ASSERT_TRUE(mag_at(&suite, 0, 5.2, 0.0, 1.0, &in));
  // The field turned CCW by delta makes the compass read the yaw delta too small.
  auto r = c.update(in.mag_x_raw, in.mag_y_raw, in.mag_z_raw);
  EXPECT_NEAR(wrap(static_cast<double>(r.yaw_rad) - (1.0 - 0.3)), 0.0, 0.006);
  EXPECT_FALSE(r.disturbed);  // a pure rotation keeps the magnitude: undetectable
  ASSERT_TRUE(mag_at(&suite, 100000, -5.0, 0.5, 1.0, &in));
  r = c.update(in.mag_x_raw, in.mag_y_raw, in.mag_z_raw);
  EXPECT_TRUE(r.disturbed);  // doubled magnitude: the firmware rejects it
  ASSERT_TRUE(mag_at(&suite, 200000, 0.0, 0.0, 1.0, &in));
  r = c.update(in.mag_x_raw, in.mag_y_raw, in.mag_z_raw);
  EXPECT_FALSE(r.disturbed);
  EXPECT_NEAR(wrap(static_cast<double>(r.yaw_rad) - 1.0), 0.0, 0.006);
}

TEST(SensorCompass, OverflowReportsMinus4096) {
  World world;
  world.magnetic.push_back({0.0, 0.0, 1.0, 0.0, 20.0});  // 394 uT: beyond +-1.3 Ga
  SensorSuite suite(world, quiet_noise(), {}, 7);
  SensorInputs in;
  ASSERT_TRUE(mag_at(&suite, 0, 0, 0, 0.5, &in));
  EXPECT_EQ(in.mag_x_raw, -4096);
  EXPECT_EQ(in.mag_y_raw, -4096);
  EXPECT_EQ(in.mag_z_raw, -4096);
  Compass c;
  EXPECT_FALSE(c.update(in.mag_x_raw, in.mag_y_raw, in.mag_z_raw).valid);
}
