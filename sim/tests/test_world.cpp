// SPDX-License-Identifier: MIT
#include "sim/world/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/util/rng.h"

using rover::sim::Box;
using rover::sim::Circle;
using rover::sim::MagneticRegion;
using rover::sim::TapePath;
using rover::sim::Wall;
using rover::sim::World;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// The contract's robot footprint.
constexpr double kLen = 0.25, kWid = 0.16;
}  // namespace

TEST(WorldRaycast, AxisAlignedBoxHeadOn) {
  World w;
  w.boxes.push_back(Box{2.0, 0.0, 1.0, 1.0, 0.0});
  double r = 0, inc = 1;
  ASSERT_TRUE(w.raycast(0, 0, 0, 10, &r, &inc));
  EXPECT_NEAR(r, 1.5, 1e-12);
  EXPECT_NEAR(inc, 0.0, 1e-9);
}

TEST(WorldRaycast, BoxObliqueIncidence) {
  World w;
  w.boxes.push_back(Box{2.0, 0.0, 1.0, 10.0, 0.0});  // face at x = 1.5
  double r = 0, inc = 0;
  ASSERT_TRUE(w.raycast(0, 0, 30 * kDeg, 10, &r, &inc));
  EXPECT_NEAR(r, 1.5 / std::cos(30 * kDeg), 1e-12);
  EXPECT_NEAR(inc, 30 * kDeg, 1e-9);
}

TEST(WorldRaycast, RotatedBoxCorner) {
  World w;
  w.boxes.push_back(Box{2.0, 0.0, 1.0, 1.0, 45 * kDeg});  // a corner points at the origin
  double r = 0, inc = 0;
  ASSERT_TRUE(w.raycast(0, 0, 0, 10, &r, &inc));
  EXPECT_NEAR(r, 2.0 - std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(inc, 45 * kDeg, 1e-6);
  // Rotated box in its own frame: a face hit head-on once the ray matches the yaw.
  World w2;
  w2.boxes.push_back(Box{std::cos(0.3) * 3, std::sin(0.3) * 3, 2.0, 1.0, 0.3});
  ASSERT_TRUE(w2.raycast(0, 0, 0.3, 10, &r, &inc));
  EXPECT_NEAR(r, 2.0, 1e-9);
  EXPECT_NEAR(inc, 0.0, 1e-6);
}

TEST(WorldRaycast, CircleCentralAndOffset) {
  World w;
  w.circles.push_back(Circle{3.0, 0.0, 1.0});
  double r = 0, inc = 1;
  ASSERT_TRUE(w.raycast(0, 0, 0, 10, &r, &inc));
  EXPECT_NEAR(r, 2.0, 1e-12);
  EXPECT_NEAR(inc, 0.0, 1e-6);
  // A ray at y = 0.5 meets the circle where the normal is 30 deg off the ray.
  ASSERT_TRUE(w.raycast(0, 0.5, 0, 10, &r, &inc));
  EXPECT_NEAR(r, 3.0 - std::sqrt(0.75), 1e-12);
  EXPECT_NEAR(inc, 30 * kDeg, 1e-9);
  EXPECT_FALSE(w.raycast(0, 1.01, 0, 10, &r, &inc));  // passes above
  EXPECT_FALSE(w.raycast(0, 0, kPi, 10, &r, &inc));   // points away
}

TEST(WorldRaycast, WallIncidenceAndEnds) {
  World w;
  w.walls.push_back(Wall{2.0, -1.0, 2.0, 1.0});
  double r = 0, inc = 0;
  ASSERT_TRUE(w.raycast(0, 0, 20 * kDeg, 10, &r, &inc));
  EXPECT_NEAR(r, 2.0 / std::cos(20 * kDeg), 1e-12);
  EXPECT_NEAR(inc, 20 * kDeg, 1e-9);
  EXPECT_FALSE(w.raycast(0, 0, 60 * kDeg, 10, &r, &inc));  // beyond the wall's end
  // From behind works too (zero thickness, both sides reflect).
  ASSERT_TRUE(w.raycast(4, 0, kPi, 10, &r, &inc));
  EXPECT_NEAR(r, 2.0, 1e-12);
  // Parallel ray: no surface to reflect.
  EXPECT_FALSE(w.raycast(0, 0, kPi / 2, 10, &r, &inc));
}

TEST(WorldRaycast, NearestOfSeveralAndMaxRange) {
  World w;
  w.boxes.push_back(Box{5.0, 0.0, 1.0, 1.0, 0.0});
  w.circles.push_back(Circle{3.0, 0.0, 0.5});
  w.walls.push_back(Wall{4.0, -1.0, 4.0, 1.0});
  double r = 0, inc = 0;
  ASSERT_TRUE(w.raycast(0, 0, 0, 10, &r, nullptr));
  EXPECT_NEAR(r, 2.5, 1e-12);
  EXPECT_FALSE(w.raycast(0, 0, 0, 2.4, &r, &inc));
  EXPECT_TRUE(w.raycast(0, 0, 0, 2.5, nullptr, nullptr));
  World empty;
  EXPECT_FALSE(empty.raycast(0, 0, 0, 100, &r, &inc));
}

TEST(WorldRaycast, StartInsideHitsAtZero) {
  World w;
  w.boxes.push_back(Box{0.0, 0.0, 1.0, 1.0, 0.3});
  double r = 1, inc = 1;
  ASSERT_TRUE(w.raycast(0.1, 0.1, 2.0, 10, &r, &inc));
  EXPECT_EQ(r, 0.0);
  World c;
  c.circles.push_back(Circle{0.0, 0.0, 1.0});
  ASSERT_TRUE(c.raycast(0.5, 0, 0, 10, &r, &inc));
  EXPECT_EQ(r, 0.0);
}

TEST(WorldTape, OnTapeUsesWidth) {
  World w;
  w.tape_width_m = 0.05;
  w.tapes.push_back(TapePath{{{0.0, 0.0}, {2.0, 0.0}}});
  EXPECT_TRUE(w.on_tape(1.0, 0.0));
  EXPECT_TRUE(w.on_tape(1.0, 0.024));
  EXPECT_FALSE(w.on_tape(1.0, 0.026));
  EXPECT_FALSE(w.on_tape(2.03, 0.0));  // beyond the end cap
  w.tape_width_m = 0.10;
  EXPECT_TRUE(w.on_tape(1.0, 0.04));
  World none;
  EXPECT_FALSE(none.on_tape(0, 0));
  EXPECT_TRUE(std::isinf(none.tape_distance_m(0, 0)));
}

TEST(WorldTape, DistanceAndProgressAlongFirstPath) {
  World w;
  // L-shaped path: 2 m East then 2 m North (4 m in all).
  w.tapes.push_back(TapePath{{{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}}});
  double prog = -1;
  EXPECT_NEAR(w.tape_distance_m(0.5, 0.1, &prog), 0.1, 1e-12);
  EXPECT_NEAR(prog, 0.125, 1e-12);
  EXPECT_NEAR(w.tape_distance_m(2.3, 1.0, &prog), 0.3, 1e-12);
  EXPECT_NEAR(prog, 0.75, 1e-12);
  w.tape_distance_m(-1.0, 0.0, &prog);
  EXPECT_NEAR(prog, 0.0, 1e-12);
  w.tape_distance_m(2.0, 5.0, &prog);
  EXPECT_NEAR(prog, 1.0, 1e-12);
  // A second tape changes the distance but not the progress (first path only).
  w.tapes.push_back(TapePath{{{0.0, 1.0}, {1.0, 1.0}}});
  EXPECT_NEAR(w.tape_distance_m(0.5, 0.9, &prog), 0.1, 1e-12);
  EXPECT_NEAR(prog, 0.125, 1e-12);
}

TEST(WorldCollision, BoxAheadClearanceAndContact) {
  World w;
  w.boxes.push_back(Box{0.3, 0.0, 0.2, 0.2, 0.0});  // near face at x = 0.2, robot front at 0.125
  EXPECT_FALSE(w.collides(0, 0, 0, kLen, kWid));
  EXPECT_NEAR(w.clearance_m(0, 0, 0, kLen, kWid), 0.075, 1e-12);
  EXPECT_TRUE(w.collides(0.1, 0, 0, kLen, kWid));
  EXPECT_EQ(w.clearance_m(0.1, 0, 0, kLen, kWid), 0.0);
  // Turned 90 deg the robot is only 0.08 m half-wide along x.
  EXPECT_NEAR(w.clearance_m(0, 0, kPi / 2, kLen, kWid), 0.12, 1e-12);
}

TEST(WorldCollision, RotatedBoxCornerAndRobotCorner) {
  World w;
  const double half_diag = std::sqrt(2.0) * 0.05;
  w.boxes.push_back(Box{0.125 + 0.1 + half_diag, 0.0, 0.1, 0.1, 45 * kDeg});
  EXPECT_NEAR(w.clearance_m(0, 0, 0, kLen, kWid), 0.1, 1e-12);
  // Robot turned 45 deg against an axis-aligned wall-like box: its corner is nearest.
  World v;
  v.boxes.push_back(Box{1.0, 0.0, 0.2, 4.0, 0.0});  // face at x = 0.9
  const double reach = (kLen / 2 + kWid / 2) * std::cos(45 * kDeg);  // corner's x extent
  EXPECT_NEAR(v.clearance_m(0.5, 0, 45 * kDeg, kLen, kWid), 0.9 - 0.5 - reach, 1e-12);
}

TEST(WorldCollision, CircleAndWall) {
  World w;
  w.circles.push_back(Circle{0.0, 0.5, 0.1});
  EXPECT_NEAR(w.clearance_m(0, 0, 0, kLen, kWid), 0.5 - 0.1 - 0.08, 1e-12);
  // Circle near the corner: Euclidean distance to the corner.
  World c;
  c.circles.push_back(Circle{0.125 + 0.3, 0.08 + 0.4, 0.1});
  EXPECT_NEAR(c.clearance_m(0, 0, 0, kLen, kWid), 0.5 - 0.1, 1e-12);
  EXPECT_TRUE(c.collides(0.3, 0.4, 0, kLen, kWid));

  World wall;
  wall.walls.push_back(Wall{0.2, -1.0, 0.2, 1.0});
  EXPECT_NEAR(wall.clearance_m(0, 0, 0, kLen, kWid), 0.075, 1e-12);
  EXPECT_TRUE(wall.collides(0.1, 0, 0, kLen, kWid));
  // A short wall wholly inside the footprint collides although no edge crosses it.
  World inner;
  inner.walls.push_back(Wall{-0.05, 0.0, 0.05, 0.0});
  EXPECT_TRUE(inner.collides(0, 0, 0.7, kLen, kWid));
  EXPECT_EQ(inner.clearance_m(0, 0, 0.7, kLen, kWid), 0.0);
}

TEST(WorldCollision, EmptyWorldIsFree) {
  World w;
  EXPECT_FALSE(w.collides(0, 0, 0, kLen, kWid));
  EXPECT_TRUE(std::isinf(w.clearance_m(0, 0, 0, kLen, kWid)));
}

TEST(WorldCollision, CollidesIffClearanceZeroAndClearanceIsLipschitz) {
  World w;
  w.boxes.push_back(Box{1.0, 0.5, 0.4, 0.3, 0.4});
  w.boxes.push_back(Box{-0.7, -0.2, 0.2, 0.6, -1.1});
  w.circles.push_back(Circle{0.2, -0.8, 0.15});
  w.walls.push_back(Wall{-1.0, 1.0, 1.5, 1.2});
  rover::sim::Rng rng(7);
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const double x = rng.uniform(-1.5, 1.8), y = rng.uniform(-1.2, 1.5), yaw = rng.uniform(-kPi, kPi);
    const double c = w.clearance_m(x, y, yaw, kLen, kWid);
    const bool col = w.collides(x, y, yaw, kLen, kWid);
    ASSERT_EQ(col, c == 0.0) << x << " " << y << " " << yaw;
    hits += col ? 1 : 0;
    // Moving the footprint by d changes the clearance by at most d.
    const double c2 = w.clearance_m(x + 0.01, y, yaw, kLen, kWid);
    ASSERT_LE(std::fabs(c2 - c), 0.01 + 1e-12);
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 2900);
}

TEST(WorldMagnetic, DeflectionSumsAndScaleMultiplies) {
  World w;
  w.magnetic.push_back(MagneticRegion{0.0, 0.0, 1.0, 0.2});
  w.magnetic.push_back(MagneticRegion{0.5, 0.0, 1.0, -0.05, 1.5});
  EXPECT_NEAR(w.magnetic_deflection_rad(0.2, 0.0), 0.15, 1e-12);
  EXPECT_NEAR(w.magnetic_deflection_rad(-0.8, 0.0), 0.2, 1e-12);
  EXPECT_EQ(w.magnetic_deflection_rad(5.0, 5.0), 0.0);
  EXPECT_NEAR(w.magnetic_field_scale(0.2, 0.0), 1.5, 1e-12);
  EXPECT_EQ(w.magnetic_field_scale(-0.8, 0.0), 1.0);
}
