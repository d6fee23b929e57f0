// SPDX-License-Identifier: MIT
#include "rover/control/cascade.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using rover::control::Cascade;
using rover::control::CascadeMeasurement;
using rover::control::CascadeMode;
using rover::control::CascadeOutput;
using rover::control::CascadeParams;
using rover::control::CascadeSetpoint;
using rover::control::CascadeVariant;
using rover::control::MotorDirection;
using rover::control::PwmMap;
using rover::control::SideCommand;
using rover::control::cascade_params;

namespace {

constexpr double kR = 0.034, kB = 0.131, kAlpha = 1.9;
constexpr double kLoss = 0.034 * 0.0735 / (2.0 * 2.344e-3);  // r f/(n_m b_m) = 0.533 rad/s
constexpr double kPi = 3.14159265358979;

// One side: first-order motor with Coulomb loss and stiction, steady state w = k_w V - loss (MODEL.md 6).
struct WheelPlant {
  double tau_s;
  double k_omega;
  double w{0.0};
  void step(const PwmMap& map, const SideCommand& c, double dt) {
    double volts = 0.0;
    if (c.direction == MotorDirection::kForward) volts = map.voltage(c.pwm);
    if (c.direction == MotorDirection::kBackward) volts = -map.voltage(c.pwm);
    const double drive = k_omega * volts;
    if (w == 0.0 && std::fabs(drive) <= kLoss) return;  // stiction
    const double s = w != 0.0 ? (w > 0.0 ? 1.0 : -1.0) : (drive > 0.0 ? 1.0 : -1.0);
    const double next = w + (drive - s * kLoss - w) / tau_s * dt;
    w = (next * w < 0.0 && std::fabs(drive) <= kLoss) ? 0.0 : next;
  }
};

struct Vehicle {
  WheelPlant left;
  WheelPlant right;
  double yaw{0.0};
  double v() const { return kR * (left.w + right.w) / 2.0; }
  double yaw_rate() const { return kR * (right.w - left.w) / (kAlpha * kB); }
};

// Model vehicle (tau 61.7 ms) or the measured one (tau 0.39 s, 18 % slower: MODEL.md 9-10).
Vehicle model_vehicle() { return Vehicle{WheelPlant{0.0617, 3.840}, WheelPlant{0.0617, 3.840}}; }
Vehicle slow_vehicle() { return Vehicle{WheelPlant{0.39, 3.15}, WheelPlant{0.39, 3.25}}; }

CascadeMeasurement measure(const Vehicle& veh) {
  CascadeMeasurement m;
  m.yaw_rad = static_cast<float>(std::atan2(std::sin(veh.yaw), std::cos(veh.yaw)));
  m.yaw_rate_rad_s = static_cast<float>(veh.yaw_rate());
  m.wheel_left_rad_s = static_cast<float>(veh.left.w);
  m.wheel_right_rad_s = static_cast<float>(veh.right.w);
  return m;
}

// Runs the controller at 20 ms over a 1 ms plant for duration_s; returns the last output.
CascadeOutput run(Cascade* c, Vehicle* veh, const CascadeSetpoint& sp, double duration_s,
                  double* max_abs_heading_err = nullptr) {
  const PwmMap map;
  CascadeOutput out;
  const int ticks = static_cast<int>(duration_s / 0.02 + 0.5);
  for (int k = 0; k < ticks; ++k) {
    out = c->update(sp, measure(*veh), 0.02f);
    for (int s = 0; s < 20; ++s) {
      veh->left.step(map, out.left, 0.001);
      veh->right.step(map, out.right, 0.001);
      veh->yaw += veh->yaw_rate() * 0.001;
    }
    if (max_abs_heading_err != nullptr) {
      const double hd = static_cast<double>(sp.heading_rad);
      const double e = std::atan2(std::sin(hd - veh->yaw), std::cos(hd - veh->yaw));
      *max_abs_heading_err = std::fmax(*max_abs_heading_err, std::fabs(e));
    }
  }
  return out;
}

CascadeSetpoint heading_sp(float v, float heading) {
  CascadeSetpoint sp;
  sp.mode = CascadeMode::kHeading;
  sp.speed_m_s = v;
  sp.heading_rad = heading;
  return sp;
}

}  // namespace

TEST(Cascade, DefaultParamsCarryRobotConstants) {
  const CascadeParams p;
  EXPECT_FLOAT_EQ(p.allocation.wheel_radius_m, 0.034f);
  EXPECT_FLOAT_EQ(p.allocation.track_m, 0.131f);
  EXPECT_FLOAT_EQ(p.allocation.alpha, 1.9f);
  EXPECT_FLOAT_EQ(p.k_omega_rad_s_v, 3.840f);
  EXPECT_FLOAT_EQ(p.motor_damping_nm_s_rad, 2.344e-3f);
  EXPECT_FLOAT_EQ(p.motors_per_side, 2.0f);
  EXPECT_FLOAT_EQ(p.rolling_resistance_n, 0.0735f);
  EXPECT_TRUE(p.feedforward);
  EXPECT_GE(p.heading.kd, 0.0f);
  const CascadeParams s = cascade_params(CascadeVariant::kSeed);
  EXPECT_FLOAT_EQ(s.heading.kp, 2.0f);
  EXPECT_FLOAT_EQ(s.heading.ki, 6.0f);
  EXPECT_FLOAT_EQ(s.heading.kd, -0.1f);
  EXPECT_FLOAT_EQ(s.wheel.kp, 3.0f);
  EXPECT_FLOAT_EQ(s.wheel.ki, 0.3f);
  EXPECT_FLOAT_EQ(s.wheel.kd, 1.2f);
  EXPECT_FALSE(s.feedforward);
}

TEST(Cascade, FeedforwardInvertsSteadyStateModel) {
  const Cascade c;
  // PWM 80 gives 5.024 V, hence w_ss = k_w V - r f/(n_m b_m) = 18.759 rad/s.
  const float w = static_cast<float>(3.840 * 5.024 - kLoss);
  EXPECT_NEAR(c.feedforward_pwm(w), 80.0f, 0.2f);
  EXPECT_NEAR(c.feedforward_pwm(-w), -80.0f, 0.2f);
  const float w150 = static_cast<float>(3.840 * 7.565 - kLoss);
  EXPECT_NEAR(c.feedforward_pwm(w150), 150.0f, 0.3f);
}

TEST(Cascade, FeedforwardIsZeroInDeadZoneAndSaturates) {
  const Cascade c;
  // 3.29 V (PWM 55) is needed for w = 12.1 rad/s; slower set-points need less than the dead band.
  EXPECT_EQ(c.feedforward_pwm(5.0f), 0.0f);
  EXPECT_EQ(c.feedforward_pwm(0.0f), 0.0f);
  EXPECT_GE(c.feedforward_pwm(12.5f), 55.0f);
  EXPECT_EQ(c.feedforward_pwm(60.0f), 255.0f);
  EXPECT_EQ(c.feedforward_pwm(std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

TEST(Cascade, StopModeBrakesBothSides) {
  Cascade c;
  CascadeSetpoint sp;
  sp.mode = CascadeMode::kStop;
  sp.speed_m_s = 0.5f;
  const CascadeOutput out = c.update(sp, CascadeMeasurement(), 0.02f);
  EXPECT_EQ(out.left.pwm, 0);
  EXPECT_EQ(out.right.pwm, 0);
  EXPECT_EQ(out.left.direction, MotorDirection::kBrake);
  EXPECT_EQ(out.right.direction, MotorDirection::kBrake);
}

TEST(Cascade, NonFiniteInputsBrake) {
  Cascade c;
  CascadeMeasurement m;
  m.wheel_left_rad_s = std::numeric_limits<float>::quiet_NaN();
  const CascadeOutput out = c.update(heading_sp(0.5f, 0.0f), m, 0.02f);
  EXPECT_EQ(out.left.direction, MotorDirection::kBrake);
  EXPECT_EQ(out.right.direction, MotorDirection::kBrake);
  EXPECT_EQ(out.left.pwm, 0);
  const CascadeOutput bad_dt = c.update(heading_sp(0.5f, 0.0f), CascadeMeasurement(), 0.0f);
  EXPECT_EQ(bad_dt.right.direction, MotorDirection::kBrake);
}

TEST(Cascade, ReverseSpeedDrivesBackward) {
  Cascade c;
  const CascadeOutput out = c.update(heading_sp(-0.5f, 0.0f), CascadeMeasurement(), 0.02f);
  EXPECT_EQ(out.left.direction, MotorDirection::kBackward);
  EXPECT_EQ(out.right.direction, MotorDirection::kBackward);
  EXPECT_GE(out.left.pwm, 55);
}

TEST(Cascade, PwmIsNeverInsideTheDeadBand) {
  Cascade c;
  Vehicle veh = model_vehicle();
  const PwmMap map;
  CascadeSetpoint sp;
  sp.mode = CascadeMode::kYawRate;
  for (int k = 0; k < 400; ++k) {
    sp.speed_m_s = 0.4f * std::sin(static_cast<float>(k) * 0.03f);
    sp.yaw_rate_rad_s = 1.5f * std::cos(static_cast<float>(k) * 0.05f);
    const CascadeOutput out = c.update(sp, measure(veh), 0.02f);
    for (const SideCommand* s : {&out.left, &out.right}) {
      EXPECT_TRUE(s->pwm == 0 || s->pwm >= 55) << "pwm " << int(s->pwm);
    }
    for (int s = 0; s < 20; ++s) {
      veh.left.step(map, out.left, 0.001);
      veh.right.step(map, out.right, 0.001);
    }
  }
}

TEST(Cascade, HoldsSpeedOnModelVehicle) {
  Cascade c;
  Vehicle veh = model_vehicle();
  run(&c, &veh, heading_sp(0.6f, 0.0f), 1.0);
  EXPECT_NEAR(veh.v(), 0.6, 0.01);
  EXPECT_NEAR(veh.yaw, 0.0, 0.01);
  // The feed-forward is the exact inverse of this plant: the integrators stay small.
  EXPECT_LT(std::fabs(c.left_pid().integral()), 5.0f);
  EXPECT_LT(std::fabs(c.right_pid().integral()), 5.0f);
}

TEST(Cascade, HoldsSpeedOnSlowUnequalVehicle) {
  Cascade c;
  Vehicle veh = slow_vehicle();
  double max_err = 0.0;
  run(&c, &veh, heading_sp(0.6f, 0.0f), 4.0, &max_err);
  EXPECT_NEAR(veh.v(), 0.6, 0.015);
  // Unequal sides (k_w 3.15 vs 3.25): the heading loop keeps the drift small.
  EXPECT_LT(max_err, 0.05);
  EXPECT_NEAR(veh.yaw, 0.0, 0.01);
}

TEST(Cascade, HeadingStepSettlesWithoutOvershootModel) {
  Cascade c;
  Vehicle veh = model_vehicle();
  run(&c, &veh, heading_sp(0.5f, 0.0f), 1.0);
  const double target = kPi / 6.0;
  double peak = -1.0;
  CascadeSetpoint sp = heading_sp(0.5f, static_cast<float>(target));
  for (int k = 0; k < 100; ++k) {
    run(&c, &veh, sp, 0.02);
    peak = std::fmax(peak, veh.yaw);
  }
  EXPECT_NEAR(veh.yaw, target, 0.02);
  EXPECT_LT(peak - target, 0.05);
}

TEST(Cascade, HeadingStepSettlesOnSlowVehicle) {
  Cascade c;
  Vehicle veh = slow_vehicle();
  run(&c, &veh, heading_sp(0.5f, 0.0f), 3.0);
  const double target = kPi / 2.0;
  double peak = -1.0;
  for (int k = 0; k < 200; ++k) {
    run(&c, &veh, heading_sp(0.5f, static_cast<float>(target)), 0.02);
    peak = std::fmax(peak, veh.yaw);
  }
  EXPECT_NEAR(veh.yaw, target, 0.03);
  EXPECT_LT(peak - target, 0.25);  // zeta ~ 0.6 with a 0.39 s inner loop
}

TEST(Cascade, HeadingTakesShortWayAcrossPi) {
  Cascade c;
  Vehicle veh = model_vehicle();
  veh.yaw = -kPi + 0.2;
  const CascadeOutput out = c.update(heading_sp(0.3f, static_cast<float>(kPi - 0.2)), measure(veh), 0.02f);
  EXPECT_NEAR(out.heading_error_rad, -0.4f, 1e-4f);
  EXPECT_LT(out.yaw_rate_cmd_rad_s, 0.0f);  // clockwise through +-pi
  run(&c, &veh, heading_sp(0.3f, static_cast<float>(kPi - 0.2)), 3.0);
  EXPECT_NEAR(std::cos(veh.yaw - (kPi - 0.2)), 1.0, 1e-3);
  EXPECT_LT(std::fabs(veh.yaw), 4.0);  // did not go the long way round
}

TEST(Cascade, YawRateModePivots) {
  Cascade c;
  Vehicle veh = model_vehicle();
  CascadeSetpoint sp;
  sp.mode = CascadeMode::kYawRate;
  sp.speed_m_s = 0.0f;
  sp.yaw_rate_rad_s = 2.0f;
  run(&c, &veh, sp, 1.0);
  // 2 rad/s needs 7.3 rad/s per wheel, below the 12.1 rad/s the motor holds at the dead band (PWM 55),
  // so the wheel PI pulses across the band: check the mean rate, not each sample.
  const double yaw0 = veh.yaw;
  const CascadeOutput out = run(&c, &veh, sp, 2.0);
  EXPECT_NEAR((veh.yaw - yaw0) / 2.0, 2.0, 0.1);
  EXPECT_NEAR(veh.v(), 0.0, 0.01);
  EXPECT_NE(out.left.direction, MotorDirection::kForward);
  EXPECT_NE(out.right.direction, MotorDirection::kBackward);
}

TEST(Cascade, FastPivotIsSmooth) {
  Cascade c;
  Vehicle veh = model_vehicle();
  CascadeSetpoint sp;
  sp.mode = CascadeMode::kYawRate;
  sp.yaw_rate_rad_s = -4.0f;  // 14.6 rad/s per wheel: above the dead-band speed
  const CascadeOutput out = run(&c, &veh, sp, 1.0);
  EXPECT_NEAR(veh.yaw_rate(), -4.0, 0.1);
  EXPECT_EQ(out.left.direction, MotorDirection::kForward);
  EXPECT_EQ(out.right.direction, MotorDirection::kBackward);
}

TEST(Cascade, YawRateSetpointIsClamped) {
  Cascade c;
  const CascadeOutput out = c.update(heading_sp(0.5f, 3.0f), CascadeMeasurement(), 0.02f);
  EXPECT_LE(out.yaw_rate_cmd_rad_s, 2.5f);
  EXPECT_GT(out.yaw_rate_cmd_rad_s, 2.0f);
}

TEST(Cascade, WheelAntiWindupAfterStall) {
  // Hold one wheel blocked for 3 s at a high set-point, then release it: no long overshoot.
  Cascade c;
  Vehicle veh = model_vehicle();
  const PwmMap map;
  CascadeSetpoint sp;
  sp.mode = CascadeMode::kYawRate;
  sp.speed_m_s = 0.9f;
  for (int k = 0; k < 150; ++k) {
    const CascadeOutput out = c.update(sp, measure(veh), 0.02f);
    EXPECT_LE(out.left.command_pwm, 255.0f);
    for (int s = 0; s < 20; ++s) veh.right.step(map, out.right, 0.001);  // left held at 0
  }
  EXPECT_LE(c.left_pid().integral(), 100.0f);
  double peak = 0.0;
  for (int k = 0; k < 100; ++k) {
    const CascadeOutput out = c.update(sp, measure(veh), 0.02f);
    for (int s = 0; s < 20; ++s) {
      veh.left.step(map, out.left, 0.001);
      veh.right.step(map, out.right, 0.001);
    }
    if (k > 25) peak = std::fmax(peak, veh.left.w);
  }
  EXPECT_LT(peak, 0.9 / kR * 1.05);
  EXPECT_NEAR(veh.left.w, 0.9 / kR, 0.5);
}

TEST(Cascade, SeedVariantIsUnstableInCcwConvention) {
  // SEED_ERRATA #21-24: the seed's allocation sign closes the heading loop with positive feedback
  // (at its 0.5 s period the robot spins); at 20 ms its K'd = 1.2 on the error difference also makes
  // the wheel loops chatter between +-255. Either way the heading never settles at pi/6.
  for (const double ts : {0.02, 0.5}) {
    Cascade c(cascade_params(CascadeVariant::kSeed));
    Vehicle veh = model_vehicle();
    const PwmMap map;
    const CascadeSetpoint sp = heading_sp(0.7f, static_cast<float>(kPi / 6.0));
    const double hd = static_cast<double>(sp.heading_rad);
    double late_err = 0.0;
    const int ticks = static_cast<int>(8.0 / ts + 0.5);
    for (int k = 0; k < ticks; ++k) {
      const CascadeOutput out = c.update(sp, measure(veh), static_cast<float>(ts));
      const int sub = static_cast<int>(ts / 0.001 + 0.5);
      for (int s = 0; s < sub; ++s) {
        veh.left.step(map, out.left, 0.001);
        veh.right.step(map, out.right, 0.001);
        veh.yaw += veh.yaw_rate() * 0.001;
      }
      if (k * ts > 6.0) {
        late_err = std::fmax(late_err, std::fabs(std::atan2(std::sin(hd - veh.yaw), std::cos(hd - veh.yaw))));
      }
    }
    EXPECT_GT(late_err, 0.3) << "T_s " << ts;
  }
}

TEST(Cascade, DefaultVariantRecoversFromSameScenario) {
  Cascade c(cascade_params(CascadeVariant::kDefault));
  Vehicle veh = model_vehicle();
  run(&c, &veh, heading_sp(0.7f, static_cast<float>(kPi / 6.0)), 8.0);
  EXPECT_NEAR(veh.yaw, kPi / 6.0, 0.02);
}
