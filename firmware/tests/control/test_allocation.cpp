// SPDX-License-Identifier: MIT
#include "rover/control/allocation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using rover::control::AllocationParams;
using rover::control::AllocationVariant;
using rover::control::Allocator;
using rover::control::WheelSpeeds;

namespace {
constexpr float kR = 0.034f, kB = 0.131f, kAlpha = 1.9f;
}

TEST(Allocation, MatchesModelFormulas) {
  const Allocator a;
  const WheelSpeeds w = a.allocate(0.5f, 1.0f);
  // MODEL.md 11: w_l = (v - alpha B yaw/2)/r, w_r = (v + alpha B yaw/2)/r.
  EXPECT_NEAR(w.left_rad_s, (0.5f - kAlpha * kB * 0.5f) / kR, 1e-4f);
  EXPECT_NEAR(w.right_rad_s, (0.5f + kAlpha * kB * 0.5f) / kR, 1e-4f);
  EXPECT_FALSE(w.limited);
  EXPECT_NEAR(w.speed_m_s, 0.5f, 1e-6f);
  EXPECT_NEAR(w.yaw_rate_rad_s, 1.0f, 1e-6f);
}

TEST(Allocation, CcwTurnSpinsRightWheelFaster) {
  const Allocator a;
  const WheelSpeeds left_turn = a.allocate(0.3f, 0.8f);
  EXPECT_GT(left_turn.right_rad_s, left_turn.left_rad_s);
  const WheelSpeeds pivot = a.allocate(0.0f, -1.0f);
  EXPECT_LT(pivot.right_rad_s, 0.0f);
  EXPECT_NEAR(pivot.left_rad_s, -pivot.right_rad_s, 1e-6f);
}

TEST(Allocation, ForwardKinematicsInvertsAllocation) {
  const Allocator a;
  for (float v : {-0.6f, -0.1f, 0.0f, 0.2f, 0.7f}) {
    for (float yaw : {-2.0f, -0.5f, 0.0f, 0.3f, 1.5f}) {
      const WheelSpeeds w = a.allocate(v, yaw);
      ASSERT_FALSE(w.limited);
      EXPECT_NEAR(a.speed_m_s(w.left_rad_s, w.right_rad_s), v, 1e-5f);
      EXPECT_NEAR(a.yaw_rate_rad_s(w.left_rad_s, w.right_rad_s), yaw, 1e-5f);
    }
  }
}

TEST(Allocation, LimitReducesSpeedAndKeepsTurn) {
  const Allocator a;
  const WheelSpeeds w = a.allocate(1.2f, 2.0f);
  EXPECT_TRUE(w.limited);
  EXPECT_NEAR(w.yaw_rate_rad_s, 2.0f, 1e-5f);
  EXPECT_NEAR(std::fmax(std::fabs(w.left_rad_s), std::fabs(w.right_rad_s)), 30.0f, 1e-4f);
  const float half = kAlpha * kB * 2.0f / (2.0f * kR);
  EXPECT_NEAR(w.speed_m_s, (30.0f - half) * kR, 1e-5f);
  EXPECT_NEAR(a.yaw_rate_rad_s(w.left_rad_s, w.right_rad_s), 2.0f, 1e-5f);
}

TEST(Allocation, LimitWorksInReverse) {
  const Allocator a;
  const WheelSpeeds w = a.allocate(-1.5f, -0.5f);
  EXPECT_TRUE(w.limited);
  EXPECT_NEAR(w.yaw_rate_rad_s, -0.5f, 1e-5f);
  EXPECT_LT(w.speed_m_s, 0.0f);
  EXPECT_NEAR(std::fmin(w.left_rad_s, w.right_rad_s), -30.0f, 1e-4f);
}

TEST(Allocation, TurnTooFastForAPivotIsScaled) {
  const Allocator a;
  const WheelSpeeds w = a.allocate(0.5f, 10.0f);
  EXPECT_TRUE(w.limited);
  EXPECT_FLOAT_EQ(w.speed_m_s, 0.0f);
  EXPECT_NEAR(w.right_rad_s, 30.0f, 1e-4f);
  EXPECT_NEAR(w.left_rad_s, -30.0f, 1e-4f);
  EXPECT_NEAR(w.yaw_rate_rad_s, 30.0f * 2.0f * kR / (kAlpha * kB), 1e-4f);
}

TEST(Allocation, AlphaOneIsDifferentialDrive) {
  AllocationParams p;
  p.alpha = 1.0f;
  const Allocator a(p);
  const WheelSpeeds w = a.allocate(0.0f, 1.0f);
  EXPECT_NEAR(w.right_rad_s * kR, kB / 2.0f, 1e-6f);
}

TEST(Allocation, SeedSignIsMirrored) {
  AllocationParams p;
  p.variant = AllocationVariant::kSeed;
  const Allocator seed(p);
  const Allocator model;
  const WheelSpeeds ws = seed.allocate(0.5f, 1.0f);
  const WheelSpeeds wm = model.allocate(0.5f, 1.0f);
  EXPECT_NEAR(ws.left_rad_s, wm.right_rad_s, 1e-5f);
  EXPECT_NEAR(ws.right_rad_s, wm.left_rad_s, 1e-5f);
  // Seen through the CCW kinematics of the real vehicle, the seed's left turn is a right turn.
  EXPECT_LT(model.yaw_rate_rad_s(ws.left_rad_s, ws.right_rad_s), 0.0f);
  // The seed had no wheel-speed limit.
  EXPECT_FALSE(seed.allocate(3.0f, 0.0f).limited);
}

TEST(Allocation, NonFiniteRequestStops) {
  const Allocator a;
  const WheelSpeeds w = a.allocate(std::numeric_limits<float>::quiet_NaN(), 0.0f);
  EXPECT_TRUE(w.limited);
  EXPECT_EQ(w.left_rad_s, 0.0f);
  EXPECT_EQ(w.right_rad_s, 0.0f);
  EXPECT_EQ(a.allocate(0.1f, std::numeric_limits<float>::infinity()).right_rad_s, 0.0f);
}
