// SPDX-License-Identifier: MIT
// MODEL.md section 9 expected numbers and physical behaviour of the vehicle model.
#include "sim/plant/skid_steer_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "sim/plant/open_loop.h"

using rover::sim::FrictionModel;
using rover::sim::OpenLoopTrace;
using rover::sim::PlantParams;
using rover::sim::PlantState;
using rover::sim::SideCommand;
using rover::sim::SkidSteerPlant;

namespace {
constexpr double kPi = 3.14159265358979323846;
const PlantParams kSeed{};

OpenLoopTrace run(double pwm_l, double pwm_r, FrictionModel model, double duration_s = 3.0, int dir_l = 1,
                  int dir_r = 1) {
  const std::size_t steps = static_cast<std::size_t>(std::lround(duration_s / 1e-3));
  return rover::sim::simulate_open_loop(kSeed, model, {SideCommand{pwm_l, dir_l, false}},
                                        {SideCommand{pwm_r, dir_r, false}}, steps, 1e-3, PlantState{});
}

double tread_cm_s(double omega) { return 100.0 * kSeed.wheel_radius_m * omega; }

double yaw_rate_at_end(const OpenLoopTrace& t) {
  return kSeed.wheel_radius_m * (t.omega_right_rad_s.back() - t.omega_left_rad_s.back()) /
         (kSeed.alpha * kSeed.track_m);
}
}  // namespace

TEST(SkidSteerPlant, StraightEightyEightyMatchesModelNumbers) {
  for (FrictionModel model : {FrictionModel::kNone, FrictionModel::kFull, FrictionModel::kTable}) {
    const OpenLoopTrace t = run(80, 80, model);
    EXPECT_NEAR(tread_cm_s(t.omega_left_rad_s.back()), 63.78, 0.01);
    EXPECT_NEAR(tread_cm_s(t.omega_right_rad_s.back()), 63.78, 0.01);
    EXPECT_NEAR(t.x_m.back(), 1.874, 0.0015);
    EXPECT_EQ(t.y_m.back(), 0.0);
    EXPECT_EQ(t.yaw_rad.back(), 0.0);
    // 95 % rise, linearly interpolated between samples: 3 tau_m with tau_m = 61.7 ms.
    const double v_final = t.omega_left_rad_s.back();
    double t95 = -1.0;
    for (std::size_t k = 1; k < t.time_s.size(); ++k) {
      if (t.omega_left_rad_s[k] >= 0.95 * v_final) {
        const double a = t.omega_left_rad_s[k - 1], b = t.omega_left_rad_s[k];
        t95 = t.time_s[k - 1] + (0.95 * v_final - a) / (b - a) * (t.time_s[k] - t.time_s[k - 1]);
        break;
      }
    }
    EXPECT_NEAR(t95, 0.184, 0.001);
  }
}

TEST(SkidSteerPlant, TurnWithoutShearFrictionIsTheSeedAsListed) {
  const OpenLoopTrace t = run(80, 150, FrictionModel::kNone);
  EXPECT_NEAR(tread_cm_s(t.omega_left_rad_s.back()), 63.78, 0.01);
  EXPECT_NEAR(tread_cm_s(t.omega_right_rad_s.back()), 96.95, 0.01);
  EXPECT_NEAR(yaw_rate_at_end(t), 1.332, 0.0005);
  EXPECT_NEAR(t.yaw_rad.back() * 180.0 / kPi, 225.5, 0.3);
}

TEST(SkidSteerPlant, TurnWithShearFrictionMatchesModelNumbers) {
  for (FrictionModel model : {FrictionModel::kFull, FrictionModel::kTable}) {
    const OpenLoopTrace t = run(80, 150, model);
    EXPECT_NEAR(tread_cm_s(t.omega_left_rad_s.back()), 70.91, 0.01);
    EXPECT_NEAR(tread_cm_s(t.omega_right_rad_s.back()), 91.06, 0.01);
    EXPECT_NEAR(yaw_rate_at_end(t), 0.810, 0.0005);
    EXPECT_NEAR(t.yaw_rad.back() * 180.0 / kPi, 136.7, 0.5);
  }
}

TEST(SkidSteerPlant, MirroredCommandsMirrorTheMotion) {
  for (FrictionModel model : {FrictionModel::kNone, FrictionModel::kFull}) {
    const OpenLoopTrace a = run(80, 150, model), b = run(150, 80, model);
    EXPECT_NEAR(a.omega_left_rad_s.back(), b.omega_right_rad_s.back(), 1e-9);
    EXPECT_NEAR(a.yaw_rad.back(), -b.yaw_rad.back(), 1e-9);
    EXPECT_NEAR(a.x_m.back(), b.x_m.back(), 1e-9);
    EXPECT_NEAR(a.y_m.back(), -b.y_m.back(), 1e-9);
  }
}

TEST(SkidSteerPlant, PivotTurnsInPlaceCounterClockwise) {
  for (FrictionModel model : {FrictionModel::kNone, FrictionModel::kFull, FrictionModel::kTable}) {
    const OpenLoopTrace t = run(150, 150, model, 2.0, -1, +1);
    EXPECT_NEAR(t.omega_left_rad_s.back(), -t.omega_right_rad_s.back(), 1e-9);
    EXPECT_GT(t.omega_right_rad_s.back(), 0.0);
    EXPECT_GT(t.yaw_rad.back(), 0.5);  // CCW: yaw increases
    EXPECT_NEAR(t.x_m.back(), 0.0, 1e-9);
    EXPECT_NEAR(t.y_m.back(), 0.0, 1e-9);
  }
  // The shear forces resist the pivot: slower than without them.
  EXPECT_LT(run(150, 150, FrictionModel::kFull, 2.0, -1, 1).yaw_rad.back(),
            run(150, 150, FrictionModel::kNone, 2.0, -1, 1).yaw_rad.back());
}

TEST(SkidSteerPlant, ReverseIsTheMirrorOfForward) {
  for (FrictionModel model : {FrictionModel::kNone, FrictionModel::kFull}) {
    const OpenLoopTrace f = run(80, 150, model), r = run(80, 150, model, 3.0, -1, -1);
    EXPECT_NEAR(r.omega_left_rad_s.back(), -f.omega_left_rad_s.back(), 1e-9);
    EXPECT_NEAR(r.omega_right_rad_s.back(), -f.omega_right_rad_s.back(), 1e-9);
    // Reversing with the right side faster turns clockwise seen from above (yaw decreases).
    EXPECT_NEAR(r.yaw_rad.back(), -f.yaw_rad.back(), 1e-9);
    EXPECT_NEAR(r.x_m.back(), -f.x_m.back(), 1e-9);
  }
}

TEST(SkidSteerPlant, NoCreepAtRestWithZeroOrDeadBandCommand) {
  for (FrictionModel model : {FrictionModel::kNone, FrictionModel::kFull, FrictionModel::kTable}) {
    for (double pwm : {0.0, 40.0, 54.0}) {
      const OpenLoopTrace t = run(pwm, pwm, model, 1.0);
      EXPECT_EQ(t.omega_left_rad_s.back(), 0.0);
      EXPECT_EQ(t.omega_right_rad_s.back(), 0.0);
      EXPECT_EQ(t.x_m.back(), 0.0);
      EXPECT_EQ(t.yaw_rad.back(), 0.0);
    }
  }
}

TEST(SkidSteerPlant, BrakingStopsExactlyAndCoastingRollsFurther) {
  for (FrictionModel model : {FrictionModel::kNone, FrictionModel::kFull}) {
    double stop_x[2];
    for (int coast = 0; coast < 2; ++coast) {
      SkidSteerPlant plant(kSeed, model);
      for (int k = 0; k < 1000; ++k) plant.step({120, 1, false}, {120, 1, false}, 1e-3);
      for (int k = 0; k < 3000; ++k) plant.step({0, 1, coast == 1}, {0, 1, coast == 1}, 1e-3);
      EXPECT_EQ(plant.state().omega_left_rad_s, 0.0);
      EXPECT_EQ(plant.state().omega_right_rad_s, 0.0);
      stop_x[coast] = plant.state().x_m;
      for (int k = 0; k < 500; ++k) plant.step({0, 1, coast == 1}, {0, 1, coast == 1}, 1e-3);
      EXPECT_EQ(plant.state().x_m, stop_x[coast]);  // stays put
    }
    EXPECT_GT(stop_x[1], stop_x[0] + 0.05);
  }
}

TEST(SkidSteerPlant, TableTracksFullWithinHalfAPercent) {
  const double cases[][2] = {{80, 150}, {150, 80}, {80, 80}, {255, 100}, {60, 255}};
  for (const auto& c : cases) {
    const OpenLoopTrace full = run(c[0], c[1], FrictionModel::kFull);
    const OpenLoopTrace table = run(c[0], c[1], FrictionModel::kTable);
    for (std::size_t k = 100; k < full.time_s.size(); k += 100) {
      EXPECT_NEAR(table.omega_left_rad_s[k], full.omega_left_rad_s[k], 0.005 * std::fabs(full.omega_left_rad_s[k]));
      EXPECT_NEAR(table.omega_right_rad_s[k], full.omega_right_rad_s[k],
                  0.005 * std::fabs(full.omega_right_rad_s[k]));
    }
  }
}

TEST(SkidSteerPlant, LowSpeedStartIsStableWithSubsteps) {
  // A slow, very asymmetric start makes the small-slip friction stiff (MODEL.md 7.4).
  SkidSteerPlant plant(kSeed, FrictionModel::kFull);
  int max_substeps = 0;
  double prev = 0.0;
  for (int k = 0; k < 2000; ++k) {
    plant.step({55, 1, false}, {255, 1, false}, 1e-3);
    max_substeps = std::max(max_substeps, plant.last_substeps());
    ASSERT_TRUE(std::isfinite(plant.state().omega_left_rad_s));
    if (k > 500) {
      EXPECT_NEAR(plant.state().omega_left_rad_s, prev, 0.05);  // no chatter
    }
    prev = plant.state().omega_left_rad_s;
  }
  EXPECT_GT(max_substeps, 1);
}

TEST(SkidSteerPlant, RejectsBadInput) {
  PlantParams bad = kSeed;
  bad.mass_kg = -1.0;
  EXPECT_THROW(SkidSteerPlant(bad, FrictionModel::kFull), std::invalid_argument);
  bad = kSeed;
  bad.alpha = NAN;
  EXPECT_THROW(SkidSteerPlant(bad, FrictionModel::kFull), std::invalid_argument);
  bad = kSeed;
  bad.patch_gap_m = 0.2;
  EXPECT_THROW(SkidSteerPlant(bad, FrictionModel::kFull), std::invalid_argument);
  SkidSteerPlant plant(kSeed, FrictionModel::kNone);
  EXPECT_THROW(plant.step({300, 1, false}, {0, 1, false}, 1e-3), std::invalid_argument);
  EXPECT_THROW(plant.step({10, 1, false}, {0, 1, false}, 0.0), std::invalid_argument);
  try {
    bad = kSeed;
    bad.wheel_radius_m = 0.0;
    SkidSteerPlant p(bad, FrictionModel::kNone);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wheel_radius_m"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("(0, 1] m"), std::string::npos);
  }
}
