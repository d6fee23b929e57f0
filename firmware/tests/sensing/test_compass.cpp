// SPDX-License-Identifier: MIT
#include "rover/sensing/compass.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

using rover::sensing::Compass;
using rover::sensing::compass_heading_to_yaw_rad;
using rover::sensing::CompassCalibrator;
using rover::sensing::CompassParams;
using rover::sensing::CompassReading;
using rover::sensing::MagAxis;
using rover::sensing::yaw_to_compass_heading_rad;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kH_ut = 19.7;     // horizontal field
constexpr double kUp_ut = -44.0;   // vertical (northern hemisphere: field points down)
constexpr double kLsbPerUt = 10.9;  // HMC5883L, +-1.3 Ga

// No declination, so magnetic and true north coincide unless a test sets it.
CompassParams plain() {
  CompassParams p;
  p.declination_rad = 0.0f;
  return p;
}

int16_t lsb(double ut) { return static_cast<int16_t>(std::lround(ut * kLsbPerUt)); }

// Raw sensor sample (sensor x forward, y left, z up) for a level robot at compass heading psi.
struct Raw {
  int16_t x, y, z;
};
Raw level_sample(double heading_rad) {
  // North, seen from the robot, lies `heading` CCW of forward.
  return {lsb(kH_ut * std::cos(heading_rad)), lsb(kH_ut * std::sin(heading_rad)), lsb(kUp_ut)};
}

// Signed difference of two angles, wrapped to (-pi, pi].
double angle_err(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

}  // namespace

TEST(Compass, HeadingAndYawAtTheCardinalPoints) {
  Compass c(plain());
  struct Case {
    double heading_deg, yaw_deg;
  };
  // north => yaw pi/2, east => 0, south => -pi/2, west => pi (the wrap keeps +pi).
  const Case cases[] = {{0, 90}, {90, 0}, {180, -90}, {270, 180}};
  for (const Case& k : cases) {
    const Raw r = level_sample(k.heading_deg * kDeg);
    const CompassReading& m = c.update(r.x, r.y, r.z);
    ASSERT_TRUE(m.valid) << k.heading_deg;
    EXPECT_NEAR(angle_err(m.heading_rad, k.heading_deg * kDeg), 0.0, 0.3 * kDeg) << k.heading_deg;
    EXPECT_NEAR(angle_err(m.yaw_rad, k.yaw_deg * kDeg), 0.0, 0.3 * kDeg) << k.heading_deg;
    EXPECT_GE(m.heading_rad, 0.0f);
    EXPECT_LT(m.heading_rad, static_cast<float>(2.0 * kPi));
    EXPECT_GT(m.yaw_rad, static_cast<float>(-kPi));
    EXPECT_LE(m.yaw_rad, static_cast<float>(kPi));
  }
  const Raw e = level_sample(90.0 * kDeg);
  EXPECT_NEAR(c.update(e.x, e.y, e.z).yaw_rad, 0.0, 0.3 * kDeg);
  const Raw n = level_sample(0.0);
  EXPECT_NEAR(c.update(n.x, n.y, n.z).yaw_rad, kPi / 2.0, 0.3 * kDeg);
}

TEST(Compass, HeadingIsClockwise) {
  // Turning right (clockwise seen from above) increases the heading and decreases the yaw.
  Compass c(plain());
  const Raw a = level_sample(30.0 * kDeg);
  const Raw b = level_sample(40.0 * kDeg);
  const float h1 = c.update(a.x, a.y, a.z).heading_rad;
  const float y1 = c.reading().yaw_rad;
  const float h2 = c.update(b.x, b.y, b.z).heading_rad;
  const float y2 = c.reading().yaw_rad;
  EXPECT_NEAR(h2 - h1, 10.0 * kDeg, 0.5 * kDeg);
  EXPECT_NEAR(y2 - y1, -10.0 * kDeg, 0.5 * kDeg);
}

TEST(Compass, DeclinationEastPositive) {
  // D = +10 deg: magnetic north is 10 deg east of true north. A magnetic heading of 0 is a true
  // heading of 10 deg, i.e. yaw 80 deg.
  CompassParams p = plain();
  p.declination_rad = static_cast<float>(10.0 * kDeg);
  Compass c(p);
  const Raw n = level_sample(0.0);
  EXPECT_NEAR(c.update(n.x, n.y, n.z).yaw_rad, 80.0 * kDeg, 0.3 * kDeg);
  EXPECT_NEAR(c.reading().heading_rad, 0.0, 0.3 * kDeg);  // the heading stays magnetic
  EXPECT_NEAR(compass_heading_to_yaw_rad(0.0f, static_cast<float>(-5.0 * kDeg)), 95.0 * kDeg, 1e-6);
}

TEST(Compass, HeadingYawConversionsAreInverse) {
  for (double yaw = -179.0; yaw <= 180.0; yaw += 7.0) {
    for (double d : {-12.0, 0.0, 3.5}) {
      const float h = yaw_to_compass_heading_rad(static_cast<float>(yaw * kDeg), static_cast<float>(d * kDeg));
      EXPECT_GE(h, 0.0f);
      EXPECT_LT(h, static_cast<float>(2.0 * kPi));
      const float back = compass_heading_to_yaw_rad(h, static_cast<float>(d * kDeg));
      EXPECT_NEAR(angle_err(back, yaw * kDeg), 0.0, 1e-5) << yaw << " " << d;
    }
  }
}

TEST(Compass, HardAndSoftIronRecoverTheHeadingOnARotatedEllipse) {
  // Distortion: raw = o + A h, with A = R(35 deg) diag(1.4, 0.75) R(-35 deg) + a small skew, so
  // a full turn traces a rotated, off-centre ellipse. The correction is S = A^-1 and offset o.
  const double th = 35.0 * kDeg;
  const double c = std::cos(th), s = std::sin(th);
  const double a1 = 1.4, a2 = 0.75;
  double A[2][2] = {{a1 * c * c + a2 * s * s, (a1 - a2) * c * s}, {(a1 - a2) * c * s, a1 * s * s + a2 * c * c}};
  A[0][1] += 0.05;
  const double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
  const double o_f = 312.0, o_l = -187.0, o_u = 55.0;  // LSB

  CompassParams p = plain();
  p.hard_iron_forward_lsb = static_cast<float>(o_f);
  p.hard_iron_left_lsb = static_cast<float>(o_l);
  p.hard_iron_up_lsb = static_cast<float>(o_u);
  p.soft_iron_ff = static_cast<float>(A[1][1] / det);
  p.soft_iron_fl = static_cast<float>(-A[0][1] / det);
  p.soft_iron_lf = static_cast<float>(-A[1][0] / det);
  p.soft_iron_ll = static_cast<float>(A[0][0] / det);
  Compass corrected(p);
  Compass raw_only(plain());

  double worst_corrected = 0.0, worst_raw = 0.0;
  for (double h = 0.0; h < 360.0; h += 5.0) {
    const double hf = kH_ut * std::cos(h * kDeg), hl = kH_ut * std::sin(h * kDeg);
    const double rf = o_f + kLsbPerUt * (A[0][0] * hf + A[0][1] * hl);
    const double rl = o_l + kLsbPerUt * (A[1][0] * hf + A[1][1] * hl);
    const int16_t x = static_cast<int16_t>(std::lround(rf));
    const int16_t y = static_cast<int16_t>(std::lround(rl));
    const int16_t z = static_cast<int16_t>(std::lround(o_u + kLsbPerUt * kUp_ut));
    const CompassReading& m = corrected.update(x, y, z);
    ASSERT_TRUE(m.valid);
    EXPECT_FALSE(m.disturbed) << h;
    EXPECT_NEAR(m.horizontal_ut, kH_ut, 0.3) << h;
    EXPECT_NEAR(m.up_ut, kUp_ut, 0.1) << h;
    worst_corrected = std::max(worst_corrected, std::fabs(angle_err(m.heading_rad, h * kDeg)));
    worst_raw = std::max(worst_raw, std::fabs(angle_err(raw_only.update(x, y, z).heading_rad, h * kDeg)));
  }
  EXPECT_LT(worst_corrected, 0.5 * kDeg);
  EXPECT_GT(worst_raw, 20.0 * kDeg);  // the distortion the correction removes
}

TEST(CompassCalibrator, MinMaxRecoversAnAxisAlignedEllipse) {
  // Hard iron (250, -90) LSB, forward gain 1.3, left gain 0.8: an axis-aligned ellipse.
  auto sample = [](double h) {
    const double f = 250.0 + 1.3 * kLsbPerUt * kH_ut * std::cos(h);
    const double l = -90.0 + 0.8 * kLsbPerUt * kH_ut * std::sin(h);
    return Raw{static_cast<int16_t>(std::lround(f)), static_cast<int16_t>(std::lround(l)), lsb(kUp_ut)};
  };
  CompassParams p = plain();
  CompassCalibrator cal(p);
  EXPECT_FALSE(cal.ready());
  EXPECT_FALSE(cal.apply(&p));
  for (double h = 0.0; h < 360.0; h += 2.0) {
    const Raw r = sample(h * kDeg);
    cal.add(r.x, r.y, r.z);
  }
  cal.add(-4096, 0, 0);  // overflow: skipped
  EXPECT_EQ(cal.count(), 180);
  ASSERT_TRUE(cal.ready());
  ASSERT_TRUE(cal.apply(&p));
  EXPECT_NEAR(p.hard_iron_forward_lsb, 250.0, 1.0);
  EXPECT_NEAR(p.hard_iron_left_lsb, -90.0, 1.0);
  EXPECT_EQ(p.soft_iron_fl, 0.0f);
  EXPECT_NEAR(p.soft_iron_ff / p.soft_iron_ll, 0.8 / 1.3, 0.01);
  EXPECT_NEAR(p.expected_field_ut, 1.05 * kH_ut, 0.05);  // the mean of the two radii
  Compass c(p);
  for (double h = 1.0; h < 360.0; h += 7.0) {
    const Raw r = sample(h * kDeg);
    const CompassReading& m = c.update(r.x, r.y, r.z);
    EXPECT_NEAR(angle_err(m.heading_rad, h * kDeg), 0.0, 0.6 * kDeg) << h;
    EXPECT_FALSE(m.disturbed) << h;
  }
  cal.restart();
  EXPECT_EQ(cal.count(), 0);
}

TEST(Compass, AxisMapForOtherMountings) {
  // Breakout rotated 180 deg about z: sensor X points back, Y right.
  CompassParams back = plain();
  back.forward_axis = MagAxis::kMinusX;
  back.left_axis = MagAxis::kMinusY;
  Compass cb(back);
  // Upside down (rotated about the forward axis): Y points right, Z down.
  CompassParams flipped = plain();
  flipped.left_axis = MagAxis::kMinusY;
  flipped.up_axis = MagAxis::kMinusZ;
  Compass cf(flipped);
  // Mounted with sensor Y forward and X right (rotated -90 deg about z).
  CompassParams turned = plain();
  turned.forward_axis = MagAxis::kPlusY;
  turned.left_axis = MagAxis::kMinusX;
  Compass ct(turned);
  for (double h = 0.0; h < 360.0; h += 30.0) {
    const Raw r = level_sample(h * kDeg);  // robot-frame field (f, l, u) in LSB
    EXPECT_NEAR(angle_err(cb.update(static_cast<int16_t>(-r.x), static_cast<int16_t>(-r.y), r.z).heading_rad,
                          h * kDeg), 0.0, 0.3 * kDeg) << h;
    EXPECT_NEAR(angle_err(cf.update(r.x, static_cast<int16_t>(-r.y), static_cast<int16_t>(-r.z)).heading_rad,
                          h * kDeg), 0.0, 0.3 * kDeg) << h;
    EXPECT_NEAR(cf.reading().up_ut, kUp_ut, 0.1);
    // sensor x = -left, sensor y = forward.
    EXPECT_NEAR(angle_err(ct.update(static_cast<int16_t>(-r.y), r.x, r.z).heading_rad, h * kDeg), 0.0, 0.3 * kDeg)
        << h;
  }
}

TEST(Compass, FieldMagnitudeFlagsADisturbance) {
  Compass c(plain());  // expected 19.7 uT +- 25 %
  const double h = 60.0 * kDeg;
  auto with_field = [&](double ut) {
    return c.update(lsb(ut * std::cos(h)), lsb(ut * std::sin(h)), lsb(kUp_ut)).disturbed;
  };
  EXPECT_FALSE(with_field(kH_ut));
  EXPECT_FALSE(with_field(kH_ut * 1.2));
  EXPECT_FALSE(with_field(kH_ut * 0.8));
  EXPECT_TRUE(with_field(kH_ut * 1.3));
  EXPECT_TRUE(with_field(kH_ut * 0.7));
  EXPECT_TRUE(with_field(kH_ut * 3.0));  // a motor or steel close by
  EXPECT_TRUE(c.reading().valid);        // still a heading, but not to be trusted
  CompassParams off = plain();
  off.expected_field_ut = 0.0f;
  Compass unchecked(off);
  EXPECT_FALSE(unchecked.update(lsb(3.0 * kH_ut), 0, 0).disturbed);
}

TEST(Compass, OverflowAndZeroFieldAreInvalid) {
  Compass c(plain());
  const Raw e = level_sample(90.0 * kDeg);
  ASSERT_TRUE(c.update(e.x, e.y, e.z).valid);
  const float yaw = c.reading().yaw_rad;
  EXPECT_FALSE(c.update(-4096, 12, 40).valid);
  EXPECT_EQ(c.reading().yaw_rad, yaw);  // last valid heading kept
  EXPECT_FALSE(c.update(0, 0, 100).valid);
  EXPECT_TRUE(c.reading().disturbed);
  EXPECT_EQ(c.reading().yaw_rad, yaw);
  EXPECT_TRUE(c.update(e.x, e.y, e.z).valid);
}

TEST(Compass, GainConvertsToMicrotesla) {
  CompassParams q = plain();
  q.lsb_per_ut = 120.0f;  // QMC5883L at 2 G
  Compass c(q);
  const CompassReading& m = c.update(2364, 0, -5280);
  EXPECT_NEAR(m.forward_ut, 19.7, 1e-4);
  EXPECT_NEAR(m.up_ut, -44.0, 1e-4);
  EXPECT_NEAR(m.horizontal_ut, 19.7, 1e-4);
}
