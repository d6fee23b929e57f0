// SPDX-License-Identifier: MIT
#include "rover/guidance/line_follower.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "rover/math/angle.h"

using rover::guidance::LineCommand;
using rover::guidance::LineFollower;
using rover::guidance::LineFollowerParams;
using rover::guidance::LineInputs;
using rover::guidance::LineSide;
using rover::guidance::LineState;
using rover::guidance::LineTransition;
using rover::guidance::LineVariant;
using rover::guidance::kLineCondCrossFlag;
using rover::guidance::kLineCondJunction;
using rover::guidance::kLineCondPivotDone;
using rover::guidance::kLineCondReverseDone;
using rover::guidance::kLineCondTimeout;
using rover::guidance::kLineNoRow;
using rover::guidance::line_follower_params;
using rover::guidance::line_match;
using rover::guidance::line_state_name;
using rover::guidance::line_table;
using rover::guidance::line_transition;

namespace {

// Bits as (L, M, R).
constexpr uint8_t b(int l, int m, int r) { return static_cast<uint8_t>((l << 2) | (m << 1) | r); }

constexpr LineVariant kD = LineVariant::kDefault;
constexpr LineVariant kS = LineVariant::kSeed;

// Expect that (state, now, prev, cond) fires `row` and leads to `next` (default side right).
void expect_row(LineVariant v, LineState s, uint8_t now, uint8_t prev, uint8_t cond, uint8_t row, LineState next,
                LineSide side = LineSide::kRight) {
  EXPECT_EQ(line_match(v, s, now, prev, cond), row)
      << line_state_name(s) << " now " << int(now) << " prev " << int(prev) << " cond " << int(cond);
  EXPECT_EQ(line_transition(v, s, now, prev, cond, side), next)
      << line_state_name(s) << " -> " << line_state_name(line_transition(v, s, now, prev, cond, side));
}

constexpr float kPiF = 3.14159265f;

}  // namespace

// ------------------------------------------------------------------ default table, one test per row

TEST(LineFollowerTable, Row00CentredGoesStraight) {
  expect_row(kD, LineState::kSlightLeft, b(0, 1, 0), b(1, 1, 0), 0, 0, LineState::kStraight);
  expect_row(kD, LineState::kSearchRight, b(0, 1, 0), b(0, 0, 1), 0, 0, LineState::kStraight);  // found again
}

TEST(LineFollowerTable, Row01LeftSensorTurnsSlightlyLeft) {
  expect_row(kD, LineState::kStraight, b(1, 0, 0), b(0, 1, 0), 0, 1, LineState::kSlightLeft);
  expect_row(kD, LineState::kStraight, b(1, 1, 0), b(0, 1, 0), 0, 1, LineState::kSlightLeft);
}

TEST(LineFollowerTable, Row02RightSensorTurnsSlightlyRight) {
  expect_row(kD, LineState::kStraight, b(0, 0, 1), b(0, 1, 0), 0, 2, LineState::kSlightRight);
  expect_row(kD, LineState::kFork, b(0, 1, 1), b(1, 0, 1), 0, 2, LineState::kSlightRight);
}

TEST(LineFollowerTable, Row03CrossingIgnoresFurtherFullBars) {
  expect_row(kD, LineState::kCrossing, b(1, 1, 1), b(1, 1, 1), kLineCondCrossFlag, 3, LineState::kCrossing);
}

TEST(LineFollowerTable, Row04FullBarWhenAlignedIsACrossing) {
  expect_row(kD, LineState::kStraight, b(1, 1, 1), b(0, 1, 0), 0, 4, LineState::kCrossing);
  // Not while a junction turn is unfinished (flag J): no row, the state is kept.
  EXPECT_EQ(line_match(kD, LineState::kStraight, b(1, 1, 1), b(0, 1, 0), kLineCondJunction), kLineNoRow);
}

TEST(LineFollowerTable, Row05FullBarAfterLeftIsALeftJunction) {
  expect_row(kD, LineState::kSlightLeft, b(1, 1, 1), b(1, 1, 0), 0, 5, LineState::kReverseLeft);
  expect_row(kD, LineState::kSlightLeft, b(1, 1, 1), b(1, 0, 0), 0, 5, LineState::kReverseLeft);
  // Flag J: re-finding the new leg after the pivot at an angle is not a second junction.
  EXPECT_EQ(line_match(kD, LineState::kSlightLeft, b(1, 1, 1), b(1, 1, 0), kLineCondJunction), kLineNoRow);
  EXPECT_EQ(line_match(kD, LineState::kSearchLeft, b(1, 1, 1), b(1, 0, 0), kLineCondJunction), kLineNoRow);
}

TEST(LineFollowerTable, Row06FullBarAfterRightIsARightJunction) {
  expect_row(kD, LineState::kSlightRight, b(1, 1, 1), b(0, 1, 1), 0, 6, LineState::kReverseRight);
  expect_row(kD, LineState::kSlightRight, b(1, 1, 1), b(0, 0, 1), 0, 6, LineState::kReverseRight);
  EXPECT_EQ(line_match(kD, LineState::kSlightRight, b(1, 1, 1), b(0, 1, 1), kLineCondJunction), kLineNoRow);
}

TEST(LineFollowerTable, Row07FullBarOtherwiseTurnsToDefaultSide) {
  expect_row(kD, LineState::kStraight, b(1, 1, 1), b(1, 1, 1), 0, 7, LineState::kReverseRight);
  expect_row(kD, LineState::kFork, b(1, 1, 1), b(1, 0, 1), 0, 7, LineState::kReverseLeft, LineSide::kLeft);
  expect_row(kD, LineState::kStraight, b(1, 1, 1), 0, 0, 7, LineState::kReverseRight);  // nothing seen before
  EXPECT_EQ(line_match(kD, LineState::kStraight, b(1, 1, 1), b(1, 1, 1), kLineCondJunction), kLineNoRow);
}

TEST(LineFollowerTable, Row08OuterPairIsAFork) {
  expect_row(kD, LineState::kStraight, b(1, 0, 1), b(0, 1, 0), 0, 8, LineState::kFork);
}

TEST(LineFollowerTable, Row09LostAfterLeftSearchesLeft) {
  expect_row(kD, LineState::kSlightLeft, 0, b(1, 0, 0), 0, 9, LineState::kSearchLeft);
  expect_row(kD, LineState::kSlightLeft, 0, b(1, 1, 0), 0, 9, LineState::kSearchLeft);
}

TEST(LineFollowerTable, Row10LostAfterRightSearchesRight) {
  expect_row(kD, LineState::kSlightRight, 0, b(0, 0, 1), 0, 10, LineState::kSearchRight);
  expect_row(kD, LineState::kSlightRight, 0, b(0, 1, 1), 0, 10, LineState::kSearchRight);
}

TEST(LineFollowerTable, Row11LostWhenCentredIsEndOfLine) {
  expect_row(kD, LineState::kStraight, 0, b(0, 1, 0), 0, 11, LineState::kEnd);
}

TEST(LineFollowerTable, Row12LostAfterCrossingIsAT) {
  expect_row(kD, LineState::kCrossing, 0, b(1, 1, 1), kLineCondCrossFlag, 12, LineState::kReverseRight);
  expect_row(kD, LineState::kCrossing, 0, b(1, 1, 1), kLineCondCrossFlag, 12, LineState::kReverseLeft,
             LineSide::kLeft);
}

TEST(LineFollowerTable, Row13LostOtherwiseSearchesDefaultSide) {
  expect_row(kD, LineState::kStraight, 0, b(1, 1, 1), 0, 13, LineState::kSearchRight);  // (1,1,1) without X
  expect_row(kD, LineState::kFork, 0, b(1, 0, 1), 0, 13, LineState::kSearchLeft, LineSide::kLeft);
  expect_row(kD, LineState::kStraight, 0, 0, 0, 13, LineState::kSearchRight);  // never saw a line
}

TEST(LineFollowerTable, Row14RealignedLeftPivotsLeft) {
  expect_row(kD, LineState::kReverseLeft, b(1, 1, 1), b(1, 1, 1), kLineCondReverseDone, 14, LineState::kPivotLeft);
  EXPECT_EQ(line_match(kD, LineState::kReverseLeft, b(1, 1, 1), b(1, 1, 1), 0), kLineNoRow);  // still moving
}

TEST(LineFollowerTable, Row15RealignedRightPivotsRight) {
  expect_row(kD, LineState::kReverseRight, 0, b(1, 1, 1), kLineCondReverseDone, 15, LineState::kPivotRight);
}

TEST(LineFollowerTable, Row16StalledPivotIsLost) {
  expect_row(kD, LineState::kPivotLeft, 0, b(0, 1, 0), kLineCondTimeout, 16, LineState::kLost);
  expect_row(kD, LineState::kPivotRight, b(1, 1, 1), b(1, 1, 1), kLineCondTimeout, 16, LineState::kLost);
}

TEST(LineFollowerTable, Row17PivotLeftWithoutLineKeepsSearchingLeft) {
  expect_row(kD, LineState::kPivotLeft, 0, b(1, 1, 1), kLineCondPivotDone, 17, LineState::kSearchLeft);
}

TEST(LineFollowerTable, Row18PivotRightWithoutLineKeepsSearchingRight) {
  expect_row(kD, LineState::kPivotRight, 0, b(1, 1, 1), kLineCondPivotDone, 18, LineState::kSearchRight);
}

TEST(LineFollowerTable, Row19PivotDoneOnLineFollows) {
  expect_row(kD, LineState::kPivotLeft, b(0, 1, 0), b(0, 1, 0), kLineCondPivotDone, 19, LineState::kStraight);
  expect_row(kD, LineState::kPivotRight, b(1, 1, 0), b(1, 1, 0), kLineCondPivotDone, 19, LineState::kStraight);
}

TEST(LineFollowerTable, Row20SearchTimeoutIsLost) {
  expect_row(kD, LineState::kSearchLeft, 0, b(1, 0, 0), kLineCondTimeout, 20, LineState::kLost);
  EXPECT_EQ(line_match(kD, LineState::kSearchLeft, 0, b(1, 0, 0), 0), kLineNoRow);  // keep searching
}

TEST(LineFollowerTable, DefaultHasTwentyOneRowsAllReachable) {
  uint8_t n = 0;
  line_table(kD, &n);
  EXPECT_EQ(n, 21);  // the row tests above cover 0..20
}

TEST(LineFollowerTable, PivotIgnoresFullBar) {
  // "Run once; ignore (1,1,1) until the pivot ends" (MODEL.md 14).
  EXPECT_EQ(line_match(kD, LineState::kPivotLeft, b(1, 1, 1), b(1, 1, 1), 0), kLineNoRow);
  EXPECT_EQ(line_match(kD, LineState::kReverseRight, b(1, 1, 1), b(0, 1, 1), 0), kLineNoRow);
}

TEST(LineFollowerTable, EndAndLostAreTerminal) {
  for (uint8_t now = 0; now < 8; ++now) {
    for (uint8_t cond = 0; cond < 16; ++cond) {
      EXPECT_EQ(line_match(kD, LineState::kEnd, now, b(0, 1, 0), cond), kLineNoRow);
      EXPECT_EQ(line_match(kD, LineState::kLost, now, b(1, 0, 0), cond), kLineNoRow);
    }
  }
}

TEST(LineFollowerTable, EveryTrackingInputHasARow) {
  // No (state, bits, P) combination of the tracking states falls through the default table.
  for (LineState s : {LineState::kStraight, LineState::kSlightLeft, LineState::kSlightRight, LineState::kCrossing,
                      LineState::kFork}) {
    for (uint8_t now = 0; now < 8; ++now) {
      for (uint8_t prev = 0; prev < 8; ++prev) {
        EXPECT_NE(line_match(kD, s, now, prev, 0), kLineNoRow) << line_state_name(s) << int(now) << int(prev);
      }
    }
  }
}

// ------------------------------------------------------------------ seed table (Table 6), one per row

TEST(LineFollowerSeedTable, Row00BackedUpRotates) {
  expect_row(kS, LineState::kReverseRight, b(1, 1, 1), b(1, 1, 1), kLineCondReverseDone, 0, LineState::kPivotRight);
  // Not backed up yet: the table's rows apply (here (3b) again: the seed keeps going backward).
  expect_row(kS, LineState::kReverseRight, b(1, 1, 1), b(1, 1, 1), 0, 8, LineState::kReverseRight);
}

TEST(LineFollowerSeedTable, Row01RotatedDrivesOn) {
  expect_row(kS, LineState::kPivotRight, 0, b(1, 1, 1), kLineCondPivotDone, 1, LineState::kStraight);
}

TEST(LineFollowerSeedTable, Row02RightSensorTurnsRight) {
  expect_row(kS, LineState::kStraight, b(0, 0, 1), b(0, 1, 0), 0, 2, LineState::kSlightRight);
  expect_row(kS, LineState::kStraight, b(0, 1, 1), b(0, 1, 0), 0, 2, LineState::kSlightRight);
  // The rotation ends as soon as a side sensor finds the line (IV.B, T-crossing photos).
  expect_row(kS, LineState::kPivotRight, b(0, 0, 1), b(1, 1, 1), 0, 2, LineState::kSlightRight);
}

TEST(LineFollowerSeedTable, Row03CentredKeepsDriving) {
  expect_row(kS, LineState::kSlightLeft, b(0, 1, 0), b(1, 0, 0), 0, 3, LineState::kStraight);
}

TEST(LineFollowerSeedTable, Row04LeftSensorTurnsLeft) {
  expect_row(kS, LineState::kStraight, b(1, 0, 0), b(0, 1, 0), 0, 4, LineState::kSlightLeft);
  expect_row(kS, LineState::kStraight, b(1, 1, 0), b(0, 1, 0), 0, 4, LineState::kSlightLeft);
}

TEST(LineFollowerSeedTable, Row05FullBarWhenAlignedKeepsDriving) {
  expect_row(kS, LineState::kStraight, b(1, 1, 1), b(0, 1, 0), 0, 5, LineState::kStraight);
}

TEST(LineFollowerSeedTable, Row06FullBarAfterLeftGoesBackAndTurnsRight) {
  expect_row(kS, LineState::kSlightLeft, b(1, 1, 1), b(1, 1, 0), 0, 6, LineState::kReverseRight);
}

TEST(LineFollowerSeedTable, Row07FullBarAfterRightGoesBackAndTurnsRight) {
  expect_row(kS, LineState::kSlightRight, b(1, 1, 1), b(0, 0, 1), 0, 7, LineState::kReverseRight);
}

TEST(LineFollowerSeedTable, Row08FullBarAfterFullBarRetriggers) {
  expect_row(kS, LineState::kStraight, b(1, 1, 1), b(1, 1, 1), 0, 8, LineState::kReverseRight);
  // SEED_ERRATA #34: still on the bar while rotating, the seed starts going backward again.
  expect_row(kS, LineState::kPivotRight, b(1, 1, 1), b(1, 1, 1), 0, 8, LineState::kReverseRight);
}

TEST(LineFollowerSeedTable, Row09LostAfterLeftTurnsHardLeft) {
  expect_row(kS, LineState::kSlightLeft, 0, b(1, 1, 0), 0, 9, LineState::kSearchLeft);
}

TEST(LineFollowerSeedTable, Row10LostAfterRightTurnsHardRight) {
  expect_row(kS, LineState::kSlightRight, 0, b(0, 0, 1), 0, 10, LineState::kSearchRight);
}

TEST(LineFollowerSeedTable, Row11LostWhenCentredStops) {
  expect_row(kS, LineState::kStraight, 0, b(0, 1, 0), 0, 11, LineState::kEnd);
}

TEST(LineFollowerSeedTable, Row12LostAfterFullBarGoesBackAndTurns) {
  expect_row(kS, LineState::kStraight, 0, b(1, 1, 1), 0, 12, LineState::kReverseRight);
}

TEST(LineFollowerSeedTable, SeedGapsOfTable6) {
  uint8_t n = 0;
  line_table(kS, &n);
  EXPECT_EQ(n, 13);
  // (1,0,1) is not covered, the search never times out, a lost start is never noticed.
  EXPECT_EQ(line_match(kS, LineState::kStraight, b(1, 0, 1), b(0, 1, 0), 0), kLineNoRow);
  EXPECT_EQ(line_transition(kS, LineState::kSearchLeft, 0, b(1, 0, 0), kLineCondTimeout, LineSide::kRight),
            LineState::kSearchLeft);
  EXPECT_EQ(line_match(kS, LineState::kStraight, 0, 0, 0), kLineNoRow);
  // The seed has no terminal state: seeing the line again after "stop" drives on.
  EXPECT_EQ(line_transition(kS, LineState::kEnd, b(0, 1, 0), b(0, 1, 0), 0, LineSide::kRight), LineState::kStraight);
}

// ------------------------------------------------------------------ the stateful step

namespace {

LineInputs in(uint8_t bits, float yaw = 0.0f, float odo = 0.0f) {
  LineInputs i;
  i.line_bits = bits;
  i.yaw_rad = yaw;
  i.odometer_m = odo;
  return i;
}

uint32_t ms(int t) { return static_cast<uint32_t>(t) * 1000u; }

}  // namespace

TEST(LineFollower, StateNamesAreDistinct) {
  std::set<std::string> names;
  for (uint8_t s = 0; s < rover::guidance::kLineStateCount; ++s) {
    const char* n = line_state_name(static_cast<LineState>(s));
    EXPECT_STRNE(n, "?");
    names.insert(n);
  }
  EXPECT_EQ(names.size(), rover::guidance::kLineStateCount);
}

TEST(LineFollower, FlashStateNamesEqualRamNames) {
  for (uint8_t s = 0; s <= rover::guidance::kLineStateCount; ++s) {  // one past the end: "?"
    EXPECT_STREQ(rover::guidance::line_state_name_flash(static_cast<LineState>(s)),
                 line_state_name(static_cast<LineState>(s)));
  }
  EXPECT_STREQ(line_state_name(static_cast<LineState>(rover::guidance::kLineStateCount)), "?");
}

TEST(LineFollower, CommandsMatchStates) {
  LineFollower f;
  const LineFollowerParams p = f.params();
  LineCommand c = f.step(in(b(0, 1, 0)), 0);
  EXPECT_EQ(c.state, LineState::kStraight);
  EXPECT_FLOAT_EQ(c.speed_m_s, p.speed_m_s);
  EXPECT_FLOAT_EQ(c.yaw_rate_rad_s, 0.0f);
  c = f.step(in(b(1, 1, 0)), ms(20));
  EXPECT_EQ(c.state, LineState::kSlightLeft);
  EXPECT_GT(c.yaw_rate_rad_s, 0.0f);  // CCW = left
  c = f.step(in(b(0, 0, 1)), ms(40));
  EXPECT_LT(c.yaw_rate_rad_s, 0.0f);
  c = f.step(in(0), ms(60));  // P = (0,0,1): hard right, a pivot
  EXPECT_EQ(c.state, LineState::kSearchRight);
  EXPECT_FLOAT_EQ(c.speed_m_s, 0.0f);
  EXPECT_FLOAT_EQ(c.yaw_rate_rad_s, -p.pivot_rate_rad_s);
  EXPECT_EQ(f.previous_bits(), b(0, 0, 1));  // P is not updated while nothing is seen
}

TEST(LineFollower, EndOfLineStopsForGood) {
  LineFollower f;
  f.step(in(b(0, 1, 0)), 0);
  const LineCommand c = f.step(in(0), ms(20));
  EXPECT_EQ(c.state, LineState::kEnd);
  EXPECT_TRUE(c.stop);
  EXPECT_EQ(f.step(in(b(0, 1, 0)), ms(40)).state, LineState::kEnd);
  f.reset();
  EXPECT_EQ(f.step(in(b(0, 1, 0)), ms(60)).state, LineState::kStraight);
}

TEST(LineFollower, XCrossingIsDrivenStraightOver) {
  LineFollower f;
  f.step(in(b(0, 1, 0)), 0);
  LineCommand c = f.step(in(b(1, 1, 1)), ms(20));
  EXPECT_EQ(c.state, LineState::kCrossing);
  EXPECT_TRUE(c.cross_flag);
  c = f.step(in(b(1, 1, 1)), ms(40));
  EXPECT_EQ(c.state, LineState::kCrossing);
  EXPECT_FLOAT_EQ(c.yaw_rate_rad_s, 0.0f);
  c = f.step(in(b(0, 1, 0)), ms(60));
  EXPECT_EQ(c.state, LineState::kStraight);
  EXPECT_FALSE(c.cross_flag);  // the line went on: it was an X
}

TEST(LineFollower, TIsBackedOntoAndTurnedToDefaultSide) {
  LineFollower f;  // default side right
  f.step(in(b(0, 1, 0), 0.0f, 1.00f), 0);
  f.step(in(b(1, 1, 1), 0.0f, 1.02f), ms(20));  // the bar reaches the T line at odometer 1.02
  f.step(in(b(1, 1, 1), 0.0f, 1.05f), ms(40));
  LineCommand c = f.step(in(0, 0.0f, 1.10f), ms(60));  // nothing beyond: a T
  EXPECT_EQ(c.state, LineState::kReverseRight);
  EXPECT_EQ(c.row, 12);
  // The centre is wanted at 1.02 + 0.135 = 1.155: still short, so creep forward...
  EXPECT_GT(c.speed_m_s, 0.0f);
  // ... overshoot while braking: back up.
  c = f.step(in(0, 0.0f, 1.20f), ms(80));
  EXPECT_EQ(c.state, LineState::kReverseRight);
  EXPECT_LT(c.speed_m_s, 0.0f);
  c = f.step(in(0, 0.0f, 1.16f), ms(100));
  EXPECT_EQ(c.state, LineState::kPivotRight);
  EXPECT_LT(c.yaw_rate_rad_s, 0.0f);
  EXPECT_FALSE(c.cross_flag);
  // Turn 80 deg with the middle sensor on the line: the pivot may end early (>= 60 deg).
  c = f.step(in(b(0, 1, 0), -1.4f, 1.16f), ms(600));
  EXPECT_EQ(c.state, LineState::kStraight);
}

TEST(LineFollower, JunctionAfterSlantPivotsTowardsTheLine) {
  LineFollower f;
  f.step(in(b(1, 1, 0), 0.0f, 0.0f), 0);
  LineCommand c = f.step(in(b(1, 1, 1), 0.0f, 0.01f), ms(20));
  EXPECT_EQ(c.state, LineState::kReverseLeft);
  EXPECT_EQ(c.row, 5);
  // (1,1,1) is ignored from now on until the pivot ends.
  c = f.step(in(b(1, 1, 1), 0.0f, 0.145f), ms(40));
  EXPECT_EQ(c.state, LineState::kPivotLeft);
  c = f.step(in(b(1, 1, 1), 0.5f, 0.145f), ms(240));
  EXPECT_EQ(c.state, LineState::kPivotLeft);
  // 90 deg without the line under the middle sensor: keep searching left.
  c = f.step(in(0, 1.6f, 0.145f), ms(700));
  EXPECT_EQ(c.state, LineState::kSearchLeft);
  c = f.step(in(b(0, 1, 0), 1.9f, 0.145f), ms(800));
  EXPECT_EQ(c.state, LineState::kStraight);
}

TEST(LineFollower, LineRefoundAtAnAngleAfterAPivotIsNotANewJunction) {
  // The SITL corner: the pivot ends beside the new leg, the search finds it with L at ~115 deg and
  // the bar crosses it obliquely, (1,1,1) after (1,1,0). Before flag J that was junction #2 (of ~9).
  LineFollower f;
  f.step(in(b(1, 1, 0), 0.0f, 0.0f), 0);
  LineCommand c = f.step(in(b(1, 1, 1), 0.0f, 0.01f), ms(20));
  ASSERT_EQ(c.state, LineState::kReverseLeft);
  EXPECT_TRUE(c.junction_flag);
  c = f.step(in(0, 0.0f, 0.145f), ms(40));
  ASSERT_EQ(c.state, LineState::kPivotLeft);
  c = f.step(in(0, 1.6f, 0.145f), ms(700));
  ASSERT_EQ(c.state, LineState::kSearchLeft);
  c = f.step(in(b(1, 0, 0), 2.0f, 0.145f), ms(860));
  EXPECT_EQ(c.state, LineState::kSlightLeft);
  c = f.step(in(b(1, 1, 0), 2.1f, 0.15f), ms(880));
  EXPECT_EQ(c.state, LineState::kSlightLeft);
  c = f.step(in(b(1, 1, 1), 2.2f, 0.155f), ms(900));
  EXPECT_EQ(c.state, LineState::kSlightLeft);  // kept: the bar is crossing the new leg
  EXPECT_EQ(c.row, kLineNoRow);
  EXPECT_TRUE(c.junction_flag);
  c = f.step(in(b(0, 1, 1), 2.1f, 0.16f), ms(920));
  EXPECT_EQ(c.state, LineState::kSlightRight);
  EXPECT_TRUE(c.junction_flag);  // (0,1,1) is not centred yet
  c = f.step(in(b(0, 1, 0), 1.8f, 0.17f), ms(940));
  EXPECT_EQ(c.state, LineState::kStraight);
  EXPECT_FALSE(c.junction_flag);  // centred on the new leg: the turn is over
  // From here a (1,1,1) is a crossing (or junction) again.
  c = f.step(in(b(1, 1, 1), 1.6f, 0.30f), ms(1300));
  EXPECT_EQ(c.state, LineState::kCrossing);
}

TEST(LineFollower, JunctionFlagEndsWithTheRunAndOnReset) {
  LineFollower f;
  f.step(in(b(0, 0, 1), 0.0f, 0.0f), 0);
  EXPECT_TRUE(f.step(in(b(1, 1, 1), 0.0f, 0.0f), ms(20)).junction_flag);
  f.reset();
  f.step(in(b(0, 0, 1), 0.0f, 0.0f), 0);
  EXPECT_FALSE(f.step(in(b(0, 0, 1), 0.0f, 0.0f), ms(20)).junction_flag);
  // A junction turn that ends lost clears the flag too (terminal states carry nothing over).
  f.step(in(b(1, 1, 1), 0.0f, 0.0f), ms(40));
  EXPECT_EQ(f.step(in(0, 0.0f, 0.135f), ms(60)).state, LineState::kPivotRight);
  const LineCommand c = f.step(in(0, 0.0f, 0.135f), ms(3200));
  EXPECT_EQ(c.state, LineState::kLost);
  EXPECT_FALSE(c.junction_flag);
}

TEST(LineFollower, PivotCountsFromTheHeadingAtTheJunction) {
  // The robot reached the junction at yaw 0 still turning left out of a slight turn; it is at
  // 0.15 rad when realigned. The 90 deg are the new line's direction, yaw ~pi/2, not 0.15 + pi/2.
  LineFollowerParams p;
  p.pivot_early_rad = 0.0f;  // only the angle ends the pivot here
  LineFollower f(p);
  f.step(in(b(1, 1, 0), 0.0f, 0.0f), 0);
  ASSERT_EQ(f.step(in(b(1, 1, 1), 0.0f, 0.0f), ms(20)).state, LineState::kReverseLeft);
  f.step(in(0, 0.10f, 0.10f), ms(300));
  ASSERT_EQ(f.step(in(0, 0.15f, 0.135f), ms(600)).state, LineState::kPivotLeft);
  EXPECT_EQ(f.step(in(0, 1.50f, 0.135f), ms(1100)).state, LineState::kPivotLeft);
  EXPECT_EQ(f.step(in(0, 1.58f, 0.135f), ms(1140)).state, LineState::kSearchLeft);  // >= pi/2 from 0
}

TEST(LineFollower, RealignEndsByTimeWithoutOdometry) {
  LineFollower f;
  f.step(in(b(0, 0, 1)), 0);
  EXPECT_EQ(f.step(in(b(1, 1, 1)), ms(20)).state, LineState::kReverseRight);
  EXPECT_EQ(f.step(in(b(1, 1, 1)), ms(2000)).state, LineState::kReverseRight);
  EXPECT_EQ(f.step(in(b(1, 1, 1)), ms(3100)).state, LineState::kPivotRight);
}

TEST(LineFollower, StalledPivotIsLost) {
  LineFollower f;
  f.step(in(b(0, 0, 1)), 0);
  f.step(in(b(1, 1, 1), 0.0f, 0.0f), ms(20));
  EXPECT_EQ(f.step(in(b(1, 1, 1), 0.0f, 0.135f), ms(40)).state, LineState::kPivotRight);
  EXPECT_EQ(f.step(in(b(1, 1, 1), 0.0f, 0.135f), ms(2000)).state, LineState::kPivotRight);
  const LineCommand c = f.step(in(0, 0.0f, 0.135f), ms(3100));
  EXPECT_EQ(c.state, LineState::kLost);
  EXPECT_TRUE(c.stop);
}

TEST(LineFollower, SearchTimesOutAfterTLost) {
  LineFollower f;
  f.step(in(b(1, 0, 0)), 0);
  EXPECT_EQ(f.step(in(0), ms(20)).state, LineState::kSearchLeft);
  EXPECT_EQ(f.step(in(0, 0.2f), ms(3900)).state, LineState::kSearchLeft);
  EXPECT_EQ(f.step(in(0, 0.3f), ms(4100)).state, LineState::kLost);
}

TEST(LineFollower, SearchGivesUpAfterAFullTurn) {
  LineFollower f;
  f.step(in(b(1, 0, 0)), 0);
  float yaw = 0.0f;
  LineCommand c;
  int k = 1;
  for (; k < 200; ++k) {
    yaw += 0.05f;  // 2.5 rad/s at 20 ms
    c = f.step(in(0, rover::math::wrap_angle_rad(yaw)), ms(20 * k));
    if (c.state == LineState::kLost) break;
  }
  EXPECT_EQ(c.state, LineState::kLost);
  EXPECT_NEAR(0.05f * static_cast<float>(k), 2.0f * kPiF, 0.1f);  // < t_lost = 4 s, so the angle fired
}

TEST(LineFollower, ForkPreference) {
  LineFollowerParams p;
  p.fork_preference = 1;
  LineFollower f(p);
  f.step(in(b(0, 1, 0)), 0);
  const LineCommand c = f.step(in(b(1, 0, 1)), ms(20));
  EXPECT_EQ(c.state, LineState::kFork);
  EXPECT_GT(c.yaw_rate_rad_s, 0.0f);
  LineFollower straight;
  straight.step(in(b(0, 1, 0)), 0);
  EXPECT_FLOAT_EQ(straight.step(in(b(1, 0, 1)), ms(20)).yaw_rate_rad_s, 0.0f);
}

TEST(LineFollower, NoLineAtStartIsLostAfterTimeout) {
  LineFollower f;
  EXPECT_EQ(f.step(in(0), 0).state, LineState::kSearchRight);
  EXPECT_EQ(f.step(in(0), ms(4200)).state, LineState::kLost);
  // The seed would drive straight on forever.
  LineFollower seed(line_follower_params(LineVariant::kSeed));
  EXPECT_EQ(seed.step(in(0), 0).state, LineState::kStraight);
  EXPECT_EQ(seed.step(in(0), ms(60000)).state, LineState::kStraight);
}

TEST(LineFollower, NonFiniteOdometryAndYawAreIgnored) {
  LineFollower f;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.step(in(b(0, 1, 0), 0.0f, 0.0f), 0);
  const LineCommand c = f.step(in(b(0, 1, 0), nan, nan), ms(20));
  EXPECT_EQ(c.state, LineState::kStraight);
  EXPECT_TRUE(std::isfinite(c.speed_m_s));
}

// ------------------------------------------------------------------ kinematic track runs

namespace {

constexpr double kPiD = 3.14159265358979;

// A taped track: 5 cm wide polylines. Sensors 0.11 m ahead of the pivot centre, L/R 4 cm either side
// of M (MODEL.md 14: w/2 + footprint/2 < s_p < w). The robot follows (v, yaw rate) commands with a
// 0.1 s first-order lag, stops (brakes) on `stop`.
struct Tape {
  std::vector<std::pair<double, double>> a, b;
  void add(double ax, double ay, double bx, double by) {
    a.push_back({ax, ay});
    b.push_back({bx, by});
  }
  bool covers(double x, double y) const {
    for (size_t i = 0; i < a.size(); ++i) {
      const double ex = b[i].first - a[i].first, ey = b[i].second - a[i].second;
      const double len2 = ex * ex + ey * ey;
      double t = ((x - a[i].first) * ex + (y - a[i].second) * ey) / len2;
      t = std::fmax(0.0, std::fmin(1.0, t));
      const double dx = x - (a[i].first + t * ex), dy = y - (a[i].second + t * ey);
      if (dx * dx + dy * dy <= 0.025 * 0.025) return true;
    }
    return false;
  }
};

struct TrackRun {
  LineState final_state{LineState::kStraight};
  double x{0.0}, y{0.0}, yaw{0.0};
  double time_s{0.0};
  std::set<LineState> visited;
  double max_off_line_s{0.0};
  int junctions{0};  // entries into a realignment (reverse) state
};

// How the simulated robot departs from the ideal unicycle.
struct TrackOptions {
  // Lateral offset of the L and R sensors from M [m] (the SITL's IR bar has 0.03).
  double lateral_m{0.04};
  // At the start of each pivot (speed 0, yaw rate != 0, after anything else) the robot keeps rolling
  // forward at lag_speed_m_s and turns at lag_rate_share of the command for pivot_lag_s, as the SITL
  // rover did at the 90 deg corner (the inner tread did not reverse for 0.33 s: the centre rolled
  // 7 cm on past the corner) [s], [m/s], [-].
  double pivot_lag_s{0.0};
  double lag_speed_m_s{0.22};
  double lag_rate_share{0.3};
};

TrackRun run_track(LineFollower* f, const Tape& tape, double x, double y, double yaw, double max_s,
                   const TrackOptions& opt = TrackOptions()) {
  TrackRun r;
  double v = 0.0, w = 0.0, odo = 0.0, unwrapped = yaw;
  double off = 0.0;
  double lag_left_s = 0.0;
  bool was_pivot = false;
  LineState last = LineState::kStraight;
  const double dt = 0.02;
  for (int k = 0; k * dt < max_s; ++k) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    auto seen = [&](double lat) { return tape.covers(x + 0.11 * c - lat * s, y + 0.11 * s + lat * c); };
    const uint8_t bits = static_cast<uint8_t>((seen(opt.lateral_m) ? 4 : 0) | (seen(0.0) ? 2 : 0) |
                                              (seen(-opt.lateral_m) ? 1 : 0));
    LineInputs i;
    i.line_bits = bits;
    i.yaw_rad = static_cast<float>(std::atan2(std::sin(unwrapped), std::cos(unwrapped)));
    i.odometer_m = static_cast<float>(odo);
    const LineCommand cmd = f->step(i, static_cast<uint32_t>(k) * 20000u);
    r.visited.insert(cmd.state);
    const bool reverse = cmd.state == LineState::kReverseLeft || cmd.state == LineState::kReverseRight;
    if (reverse && last != LineState::kReverseLeft && last != LineState::kReverseRight) ++r.junctions;
    last = cmd.state;
    off = bits == 0 ? off + dt : 0.0;
    r.max_off_line_s = std::fmax(r.max_off_line_s, off);
    if (cmd.state == LineState::kEnd || cmd.state == LineState::kLost) {
      r.final_state = cmd.state;
      r.time_s = k * dt;
      break;
    }
    double vc = cmd.stop ? 0.0 : double(cmd.speed_m_s), wc = cmd.stop ? 0.0 : double(cmd.yaw_rate_rad_s);
    const bool pivot = !cmd.stop && vc == 0.0 && wc != 0.0;
    if (pivot && !was_pivot) lag_left_s = opt.pivot_lag_s;
    was_pivot = pivot;
    if (pivot && lag_left_s > 0.0) {
      vc = opt.lag_speed_m_s;
      wc *= opt.lag_rate_share;
      lag_left_s -= dt;
    }
    for (int sub = 0; sub < 4; ++sub) {
      const double h = dt / 4.0;
      v += (vc - v) / 0.1 * h;
      w += (wc - w) / 0.1 * h;
      x += v * std::cos(yaw) * h;
      y += v * std::sin(yaw) * h;
      yaw += w * h;
      unwrapped += w * h;
      odo += v * h;
    }
    r.final_state = cmd.state;
    r.time_s = k * dt;
  }
  r.x = x;
  r.y = y;
  r.yaw = std::atan2(std::sin(yaw), std::cos(yaw));
  return r;
}

}  // namespace

TEST(LineFollowerTrack, NinetyDegreeCornerLeft) {
  Tape t;
  t.add(0.0, 0.0, 1.0, 0.0);
  t.add(1.0, 0.0, 1.0, 1.0);
  LineFollower f;
  const TrackRun r = run_track(&f, t, -0.05, 0.0, 0.0, 30.0);
  EXPECT_EQ(r.final_state, LineState::kEnd);
  EXPECT_NEAR(r.x, 1.0, 0.06);
  EXPECT_GT(r.y, 0.75);  // reached the far end of the second leg
  EXPECT_NEAR(r.yaw, kPiD / 2.0, 0.4);
  EXPECT_TRUE(r.visited.count(LineState::kSearchLeft) || r.visited.count(LineState::kReverseLeft));
}

TEST(LineFollowerTrack, NinetyDegreeCornerRight) {
  Tape t;
  t.add(0.0, 0.0, 1.0, 0.0);
  t.add(1.0, 0.0, 1.0, -1.0);
  LineFollower f;
  const TrackRun r = run_track(&f, t, -0.05, 0.0, 0.0, 30.0);
  EXPECT_EQ(r.final_state, LineState::kEnd);
  EXPECT_NEAR(r.x, 1.0, 0.06);
  EXPECT_LT(r.y, -0.75);
  EXPECT_NEAR(r.yaw, -kPiD / 2.0, 0.4);
}

TEST(LineFollowerTrack, CornerTakenOnceWhenThePivotDrifts) {
  // The SITL's line-corner-90 (seed 1): the pivot started with the centre rolling on past the
  // corner, so the 90 deg pivot ended with the new leg beside the bar; the search found it at
  // ~115 deg and the bar, crossing the tape at 45 deg, read (1,1,1) after (1,1,0): a new "junction"
  // every time (reverse -> pivot -> search ~9 times, 35 s). It must be one junction, then follow.
  // The second leg's tape starts a little beyond the first's centreline (an overlapping corner; in
  // the SITL the comparators' ambient offsets did the same): the outer sensor on the new leg's side
  // sees it first, (1,1,0), then the other one, (1,1,1) after (1,x,0): a junction, as in the SITL.
  for (double sign : {1.0, -1.0}) {
    for (double lateral : {0.03, 0.04}) {
      for (double lag : {0.0, 0.2, 0.33, 0.45}) {
        Tape t;
        t.add(0.0, 0.0, 1.0, 0.0);
        t.add(1.0, -sign * (lateral - 0.022), 1.0, sign * 1.0);
        LineFollower f;
        TrackOptions opt;
        opt.lateral_m = lateral;
        opt.pivot_lag_s = lag;
        const TrackRun r = run_track(&f, t, -0.05, 0.0, 0.0, 30.0, opt);
        const std::string what = "side " + std::to_string(sign) + " lateral " + std::to_string(lateral) +
                                 " lag " + std::to_string(lag);
        EXPECT_EQ(r.final_state, LineState::kEnd) << what;
        EXPECT_EQ(r.junctions, 1) << what;
        EXPECT_NEAR(r.x, 1.0, 0.06) << what;
        EXPECT_GT(sign * r.y, 0.75) << what;
        EXPECT_NEAR(r.yaw, sign * kPiD / 2.0, 0.4) << what;
        EXPECT_LT(r.time_s, 10.0) << what;  // 2 m at 0.35 m/s is 5.7 s; one corner manoeuvre ~3 s
      }
    }
  }
}

TEST(LineFollowerTrack, XCrossingGoesStraightOver) {
  Tape t;
  t.add(0.0, 0.0, 2.0, 0.0);
  t.add(1.0, -0.5, 1.0, 0.5);
  LineFollower f;
  const TrackRun r = run_track(&f, t, -0.05, 0.0, 0.0, 30.0);
  EXPECT_EQ(r.final_state, LineState::kEnd);
  EXPECT_GT(r.x, 1.8);
  EXPECT_NEAR(r.y, 0.0, 0.05);
  EXPECT_TRUE(r.visited.count(LineState::kCrossing));
  EXPECT_FALSE(r.visited.count(LineState::kPivotLeft) || r.visited.count(LineState::kPivotRight));
}

TEST(LineFollowerTrack, TJunctionTurnsToDefaultSide) {
  Tape t;
  t.add(0.0, 0.0, 1.0, 0.0);
  t.add(1.0, -0.6, 1.0, 0.6);
  for (LineSide side : {LineSide::kRight, LineSide::kLeft}) {
    LineFollowerParams p;
    p.default_side = side;
    LineFollower f(p);
    const TrackRun r = run_track(&f, t, -0.05, 0.0, 0.0, 30.0);
    const double sgn = side == LineSide::kLeft ? 1.0 : -1.0;
    EXPECT_EQ(r.final_state, LineState::kEnd) << int(side);
    EXPECT_NEAR(r.x, 1.0, 0.06) << int(side);
    EXPECT_GT(sgn * r.y, 0.35) << int(side);
    EXPECT_NEAR(r.yaw, sgn * kPiD / 2.0, 0.4) << int(side);
  }
}

TEST(LineFollowerTrack, GentleCurveIsTracked) {
  // Quarter circle of radius 0.5 m as 12 chords, then a straight.
  Tape t;
  double px = 0.0, py = 0.0;
  for (int i = 1; i <= 12; ++i) {
    const double a = (kPiD / 2.0) * i / 12.0;
    const double nx = 0.5 * std::sin(a), ny = 0.5 - 0.5 * std::cos(a);
    t.add(px, py, nx, ny);
    px = nx;
    py = ny;
  }
  t.add(px, py, px, py + 0.6);
  LineFollower f;
  const TrackRun r = run_track(&f, t, -0.05, 0.0, 0.0, 30.0);
  EXPECT_EQ(r.final_state, LineState::kEnd);
  EXPECT_GT(r.y, 0.9);
  EXPECT_LT(r.max_off_line_s, 1.0);
}

TEST(LineFollowerTrack, NoLineIsLost) {
  LineFollower f;
  const TrackRun r = run_track(&f, Tape{}, 0.0, 0.0, 0.0, 30.0);
  EXPECT_EQ(r.final_state, LineState::kLost);
  EXPECT_LT(r.time_s, 5.0);
}

TEST(LineFollowerTrack, SeedTurnsRightAtT) {
  // The seed's only junction turn is to the right (IV.B) and it does take it on this track.
  Tape t;
  t.add(0.0, 0.0, 1.0, 0.0);
  t.add(1.0, -0.6, 1.0, 0.6);
  LineFollower seed(line_follower_params(LineVariant::kSeed));
  const TrackRun r = run_track(&seed, t, -0.05, 0.0, 0.0, 30.0);
  EXPECT_EQ(r.final_state, LineState::kEnd);
  EXPECT_LT(r.y, -0.35);
}

TEST(LineFollowerTrack, SeedNeverGivesUp) {
  // Started off the line the seed drives on (no row for (0,0,0) without a P), and it never times out.
  LineFollower seed(line_follower_params(LineVariant::kSeed));
  const TrackRun r = run_track(&seed, Tape{}, 0.0, 0.0, 0.0, 30.0);
  EXPECT_EQ(r.final_state, LineState::kStraight);
  EXPECT_GT(r.x, 5.0);
}
