// SPDX-License-Identifier: MIT
#include "rover/guidance/potential_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "rover/math/angle.h"
#include "rover/sensing/sonar.h"

using rover::guidance::FieldCommand;
using rover::guidance::FieldMode;
using rover::guidance::FieldVariant;
using rover::guidance::ObstaclePoint;
using rover::guidance::PotentialField;
using rover::guidance::PotentialFieldParams;
using rover::guidance::field_mode_name;
using rover::guidance::potential_field_params;
using rover::math::Vec2;

namespace {

constexpr float kPiF = 3.14159265f;

// ---------------------------------------------------------------------------------------------
// MEGAROVER_TRACE=1 prints the runs that pass a trace name (pose, mode, command every 0.2 s).
// Point-mass world: line-segment obstacles, three HC-SR04 cones (each approximated by 7 rays over
// +-15 deg, nearest hit, 4 m max, point placed on the beam axis as the real sonar reports it), and a
// unicycle with speed, acceleration and turn-rate limits standing in for the controller.
// ---------------------------------------------------------------------------------------------

struct Segment {
  Vec2 a;
  Vec2 b;
};

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Distance along the ray (origin o, unit direction u) to segment s, or +inf.
double ray_hit(const Vec2& o, double ux, double uy, const Segment& s) {
  const double ex = double(s.b.x) - double(s.a.x), ey = double(s.b.y) - double(s.a.y);
  const double denom = cross(ux, uy, ex, ey);
  if (std::fabs(denom) < 1e-12) return std::numeric_limits<double>::infinity();
  const double wx = double(s.a.x) - double(o.x), wy = double(s.a.y) - double(o.y);
  const double t = cross(wx, wy, ex, ey) / denom;
  const double u = cross(wx, wy, ux, uy) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return std::numeric_limits<double>::infinity();
  return t;
}

double point_segment_distance(double px, double py, const Segment& s) {
  const double ex = double(s.b.x) - double(s.a.x), ey = double(s.b.y) - double(s.a.y);
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0.0 ? ((px - double(s.a.x)) * ex + (py - double(s.a.y)) * ey) / len2 : 0.0;
  t = std::fmax(0.0, std::fmin(1.0, t));
  const double dx = px - (double(s.a.x) + t * ex), dy = py - (double(s.a.y) + t * ey);
  return std::sqrt(dx * dx + dy * dy);
}

struct World {
  std::vector<Segment> walls;
  double clearance(double x, double y) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& s : walls) best = std::fmin(best, point_segment_distance(x, y, s));
    return best;
  }
};

// Sensor imperfections for the robustness runs.
struct SonarNoise {
  bool staggered{false};  // one sonar per 20 ms tick, in turn (each refreshed every 60 ms)
  double range_sigma_m{0.0};
  double dropout{0.0};  // probability an echo is missed
  std::mt19937* rng{nullptr};
};

// The three sonars of the robot: echo points in the world for pose (x, y, yaw).
std::vector<ObstaclePoint> sonar_points(const World& w, double x, double y, double yaw, const SonarNoise& noise = {},
                                        int tick = 0) {
  using rover::sensing::SonarGeometry;
  using rover::sensing::SonarId;
  const SonarGeometry geo;
  std::vector<ObstaclePoint> out;
  int index = -1;
  for (SonarId id : {SonarId::kLeft, SonarId::kMiddle, SonarId::kRight}) {
    ++index;
    if (noise.staggered && index != tick % 3) continue;
    const auto& m = geo.mount(id);
    const double c = std::cos(yaw), s = std::sin(yaw);
    const Vec2 origin(static_cast<float>(x + c * double(m.x_m) - s * double(m.y_m)),
                      static_cast<float>(y + s * double(m.x_m) + c * double(m.y_m)));
    double range = std::numeric_limits<double>::infinity();
    for (int k = -3; k <= 3; ++k) {
      const double a = yaw + double(m.yaw_rad) + double(k) * (15.0 / 3.0) * 3.14159265358979 / 180.0;
      for (const Segment& seg : w.walls) range = std::fmin(range, ray_hit(origin, std::cos(a), std::sin(a), seg));
    }
    if (noise.rng != nullptr) {
      if (std::uniform_real_distribution<double>(0.0, 1.0)(*noise.rng) < noise.dropout) continue;
      range += std::normal_distribution<double>(0.0, noise.range_sigma_m)(*noise.rng);
    }
    if (range > 4.0 || range < 0.02) continue;  // no echo
    ObstaclePoint p;
    p.position_m = rover::sensing::sonar_world_point(m, static_cast<float>(x), static_cast<float>(y),
                                                     static_cast<float>(yaw), static_cast<float>(range));
    p.bearing_rad = m.yaw_rad;
    out.push_back(p);
  }
  return out;
}

// The body (0.25 m x 0.16 m) touches a wall when its centre is this close.
constexpr double kContactDistance = 0.08;

struct RunResult {
  bool reached{false};
  double time_s{0.0};
  double min_clearance_m{std::numeric_limits<double>::infinity()};
  double final_distance_m{0.0};
  int escapes{0};
  int contacts{0};
  double x{0.0}, y{0.0};
};

struct Robot {
  double x{0.0}, y{0.0}, yaw{0.0}, v{0.0};
};

RunResult drive(PotentialField* pf, const World& w, Robot r, Vec2 target, double max_time_s,
                const char* trace_name = nullptr, const SonarNoise& noise = {},
                const std::function<void(PotentialField*)>& between_updates = {}) {
  const double dt = 0.02;
  RunResult res;
  const bool trace = trace_name != nullptr && std::getenv("MEGAROVER_TRACE") != nullptr;
  for (int k = 0; k * dt < max_time_s; ++k) {
    const std::vector<ObstaclePoint> pts = sonar_points(w, r.x, r.y, r.yaw, noise, k);
    const uint32_t now_us = static_cast<uint32_t>(k) * 20000u;
    const FieldCommand cmd = pf->update(Vec2(static_cast<float>(r.x), static_cast<float>(r.y)),
                                        static_cast<float>(r.yaw), target, pts.data(),
                                        static_cast<uint8_t>(pts.size()), now_us);
    if (between_updates) between_updates(pf);
    if (cmd.escape_started) ++res.escapes;
    if (trace && k % 10 == 0) {
      std::printf("%s t=%.2f x=%.3f y=%.3f yaw=%.2f v=%.2f mode=%s vd=%.2f phid=%.2f d=%.2f clr=%.3f\n", trace_name,
                  k * dt, r.x, r.y, r.yaw, r.v, field_mode_name(cmd.mode), double(cmd.speed_m_s),
                  double(cmd.heading_rad), double(cmd.distance_to_target_m), w.clearance(r.x, r.y));
    }
    if (cmd.mode == FieldMode::kReached) {
      res.reached = true;
      res.time_s = k * dt;
      break;
    }
    // Unicycle standing in for the cascade: heading P loop with the controller's 2.5 rad/s limit,
    // acceleration limited speed.
    const double e = std::atan2(std::sin(double(cmd.heading_rad) - r.yaw), std::cos(double(cmd.heading_rad) - r.yaw));
    const double yaw_rate = std::fmax(-2.5, std::fmin(2.5, 3.0 * e));
    const double dv = std::fmax(-2.0 * dt, std::fmin(2.0 * dt, double(cmd.speed_m_s) - r.v));
    r.v = std::fmax(0.0, r.v + dv);
    const double nx = r.x + r.v * std::cos(r.yaw) * dt;
    const double ny = r.y + r.v * std::sin(r.yaw) * dt;
    if (w.clearance(nx, ny) < kContactDistance) {
      ++res.contacts;  // bumper on the wall: the wall wins
      r.v = 0.0;
    } else {
      r.x = nx;
      r.y = ny;
    }
    r.yaw = std::atan2(std::sin(r.yaw + yaw_rate * dt), std::cos(r.yaw + yaw_rate * dt));
    res.min_clearance_m = std::fmin(res.min_clearance_m, w.clearance(r.x, r.y));
    res.time_s = k * dt;
  }
  res.x = r.x;
  res.y = r.y;
  res.final_distance_m = std::hypot(double(target.x) - r.x, double(target.y) - r.y);
  return res;
}

Segment seg(float ax, float ay, float bx, float by) { return Segment{Vec2(ax, ay), Vec2(bx, by)}; }

// U pocket opening towards the robot, its bottom between robot and target.
World u_pocket() {
  return World{{seg(2.0f, -0.6f, 2.0f, 0.6f), seg(1.2f, 0.6f, 2.0f, 0.6f), seg(1.2f, -0.6f, 2.0f, -0.6f)}};
}
// A 2 m wall square across the way.
World wall() { return World{{seg(1.5f, -1.0f, 1.5f, 1.0f)}}; }
// A 3 m wall with a 14 cm gap in the middle: narrower than the 16 cm robot.
World narrow_gap() { return World{{seg(1.5f, -1.5f, 1.5f, -0.07f), seg(1.5f, 0.07f, 1.5f, 1.5f)}}; }

// Robot body: 0.25 m x 0.16 m; the centre must stay this far from any wall.
constexpr double kBodyClearance = 0.12;

ObstaclePoint point_at(float x, float y, float bearing) {
  ObstaclePoint p;
  p.position_m = Vec2(x, y);
  p.bearing_rad = bearing;
  return p;
}

}  // namespace

// ------------------------------------------------------------------ laws

TEST(PotentialField, ConicAttractionHasConstantMagnitude) {
  PotentialFieldParams p;
  p.quadratic_radius_m = 0.0f;
  const PotentialField pf(p);
  const Vec2 f = pf.attraction(Vec2(1.0f, 1.0f), Vec2(4.0f, 5.0f));
  EXPECT_NEAR(f.norm(), 0.6f, 1e-6f);
  EXPECT_NEAR(f.x, 0.6f * 3.0f / 5.0f, 1e-6f);  // towards the target (SEED_ERRATA #29)
  EXPECT_NEAR(f.y, 0.6f * 4.0f / 5.0f, 1e-6f);
}

TEST(PotentialField, QuadraticAttractionInsideRadius) {
  const PotentialField pf;  // d_q = 0.6 m
  const Vec2 f = pf.attraction(Vec2(0.0f, 0.0f), Vec2(0.3f, 0.0f));
  EXPECT_NEAR(f.x, 0.6f * 0.3f / 0.6f, 1e-6f);
  const Vec2 g = pf.attraction(Vec2(0.0f, 0.0f), Vec2(0.0f, 2.0f));
  EXPECT_NEAR(g.y, 0.6f, 1e-6f);
  // Continuous at d_q.
  EXPECT_NEAR(pf.attraction(Vec2(), Vec2(0.6f, 0.0f)).x, pf.attraction(Vec2(), Vec2(0.59999f, 0.0f)).x, 1e-4f);
}

TEST(PotentialField, RepulsionLawAndCutoff) {
  const PotentialField pf;  // K_o 0.035, d0 1.0
  const Vec2 f = pf.repulsion(Vec2(0.0f, 0.0f), point_at(0.5f, 0.0f, 0.0f));
  // K_o (1/d - 1/d0)/d^2 = 0.035 * (2 - 1)/0.25, pointing away from the echo.
  EXPECT_NEAR(f.x, -0.14f, 1e-5f);
  EXPECT_NEAR(f.y, 0.0f, 1e-6f);
  EXPECT_EQ(pf.repulsion(Vec2(), point_at(0.0f, 1.0f, 0.0f)).norm(), 0.0f);
  EXPECT_EQ(pf.repulsion(Vec2(), point_at(3.0f, 0.0f, 0.5f)).norm(), 0.0f);
  // Same law for a side sonar.
  EXPECT_NEAR(pf.repulsion(Vec2(), point_at(0.0f, 0.5f, 0.52f)).y, -0.14f, 1e-5f);
  // Grows without bound as d -> 0 but stays finite at the 2 cm floor.
  const Vec2 close = pf.repulsion(Vec2(), point_at(0.001f, 0.0f, 0.0f));
  EXPECT_TRUE(std::isfinite(close.x));
  EXPECT_LT(close.x, -1000.0f);
}

TEST(PotentialField, SeedLawsInSi) {
  const PotentialField pf(potential_field_params(FieldVariant::kSeed));
  // Side: K_LR/d = 0.04/0.2 = 0.2 m/s; middle: K_M/d^2 = 0.032/0.04 = 0.8 m/s (SEED_ERRATA #31).
  EXPECT_NEAR(pf.repulsion(Vec2(), point_at(0.2f, 0.0f, kPiF / 6.0f)).x, -0.2f, 1e-5f);
  EXPECT_NEAR(pf.repulsion(Vec2(), point_at(0.2f, 0.0f, 0.0f)).x, -0.8f, 1e-5f);
  // No cut-off: a wall 3 m away still repels.
  EXPECT_LT(pf.repulsion(Vec2(), point_at(3.0f, 0.0f, 0.0f)).x, 0.0f);
  // Conic attraction with K_t = 0.72 m/s.
  EXPECT_NEAR(pf.attraction(Vec2(), Vec2(0.3f, 0.4f)).norm(), 0.72f, 1e-6f);
}

TEST(PotentialField, SeedParamsAreTable5) {
  const PotentialFieldParams p = potential_field_params(FieldVariant::kSeed);
  EXPECT_EQ(p.variant, FieldVariant::kSeed);
  EXPECT_FLOAT_EQ(p.attraction_gain_m_s, 0.72f);
  EXPECT_FLOAT_EQ(p.seed_side_gain, 0.04f);
  EXPECT_FLOAT_EQ(p.seed_middle_gain, 0.032f);
  EXPECT_FLOAT_EQ(p.seed_local_min_speed_m_s, 0.60f);
  EXPECT_FLOAT_EQ(p.speed_max_m_s, 1.0f);
  EXPECT_FLOAT_EQ(p.seed_escape_speed_m_s, 0.55f);
  EXPECT_FLOAT_EQ(p.reach_distance_m, 0.30f);
  EXPECT_FLOAT_EQ(p.seed_escape_gain, 3.0f);
}

// ------------------------------------------------------------------ command

TEST(PotentialField, FreeSpaceCommandPointsAtTarget) {
  PotentialField pf;
  const FieldCommand c = pf.update(Vec2(0.0f, 0.0f), 0.0f, Vec2(-2.0f, -2.0f), nullptr, 0, 0);
  EXPECT_EQ(c.mode, FieldMode::kAttract);
  EXPECT_NEAR(c.heading_rad, -3.0f * kPiF / 4.0f, 1e-5f);  // atan2, third quadrant (SEED_ERRATA #28)
  // Facing away (135 deg off): turn on the spot first.
  EXPECT_EQ(c.speed_m_s, 0.0f);
  const FieldCommand d = pf.update(Vec2(0.0f, 0.0f), -3.0f * kPiF / 4.0f, Vec2(-2.0f, -2.0f), nullptr, 0, 20000);
  EXPECT_NEAR(d.speed_m_s, 0.6f, 1e-5f);
  EXPECT_NEAR(d.distance_to_target_m, std::sqrt(8.0f), 1e-5f);
}

TEST(PotentialField, SpeedIsLimited) {
  PotentialFieldParams p;
  p.attraction_gain_m_s = 3.0f;
  PotentialField pf(p);
  EXPECT_NEAR(pf.update(Vec2(), 0.0f, Vec2(5.0f, 0.0f), nullptr, 0, 0).speed_m_s, 0.8f, 1e-6f);
}

TEST(PotentialField, ObstacleAheadDeflectsAndSlows) {
  PotentialField pf;
  const ObstaclePoint pts[] = {point_at(0.5f, 0.1f, 0.0f)};
  const FieldCommand c = pf.update(Vec2(), 0.0f, Vec2(3.0f, 0.0f), pts, 1, 0);
  EXPECT_LT(c.heading_rad, 0.0f);  // echo slightly left: veer right
  EXPECT_LT(c.speed_m_s, 0.6f);
}

TEST(PotentialField, StopsAtTargetAndHoldsWithHysteresis) {
  PotentialField pf;
  FieldCommand c = pf.update(Vec2(0.0f, 0.0f), 0.7f, Vec2(0.25f, 0.0f), nullptr, 0, 0);
  EXPECT_EQ(c.mode, FieldMode::kReached);
  EXPECT_TRUE(c.reached);
  EXPECT_EQ(c.speed_m_s, 0.0f);
  EXPECT_FLOAT_EQ(c.heading_rad, 0.7f);  // phi_d = phi
  c = pf.update(Vec2(-0.15f, 0.0f), 0.7f, Vec2(0.25f, 0.0f), nullptr, 0, 20000);  // 0.40 m: still held
  EXPECT_EQ(c.mode, FieldMode::kReached);
  EXPECT_FALSE(c.reached);
  c = pf.update(Vec2(-0.3f, 0.0f), 0.0f, Vec2(0.25f, 0.0f), nullptr, 0, 40000);  // 0.55 m: released
  EXPECT_EQ(c.mode, FieldMode::kAttract);
  // A new target is always pursued.
  c = pf.update(Vec2(0.0f, 0.0f), 0.0f, Vec2(0.2f, 0.0f), nullptr, 0, 60000);
  EXPECT_EQ(c.mode, FieldMode::kReached);
}

TEST(PotentialField, BadPoseStandsStill) {
  PotentialField pf;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const FieldCommand c = pf.update(Vec2(nan, 0.0f), 0.3f, Vec2(1.0f, 0.0f), nullptr, 0, 0);
  EXPECT_EQ(c.speed_m_s, 0.0f);
  EXPECT_FLOAT_EQ(c.heading_rad, 0.3f);
  // Non-finite echoes are ignored.
  const ObstaclePoint pts[] = {point_at(nan, 0.0f, 0.0f)};
  const FieldCommand d = pf.update(Vec2(), 0.0f, Vec2(3.0f, 0.0f), pts, 1, 20000);
  EXPECT_NEAR(d.speed_m_s, 0.6f, 1e-5f);
  EXPECT_EQ(pf.memory_count(), 0);
}

TEST(PotentialField, StagnationByWeakForceStartsEscape) {
  PotentialField pf;
  // An echo dead ahead whose repulsion cancels the attraction: |f| ~ 0.
  // K_o (1/d - 1)/d^2 = 0.6 at d ~ 0.338 m.
  const ObstaclePoint pts[] = {point_at(0.338f, 0.0f, 0.0f)};
  FieldCommand c;
  int started = 0;
  for (int k = 0; k <= 30; ++k) {
    c = pf.update(Vec2(), 0.0f, Vec2(3.0f, 0.0f), pts, 1, static_cast<uint32_t>(k) * 20000u);
    started += c.escape_started ? 1 : 0;
    if (k < 20) {
      EXPECT_EQ(c.mode, FieldMode::kAttract) << k;  // needs stagnation_hold_s = 0.5 s
    }
  }
  EXPECT_EQ(c.mode, FieldMode::kEscape);
  EXPECT_EQ(started, 1);
  EXPECT_NE(c.follow_side, 0);
  // Follow the boundary: head along it (about +-90 deg), not into it.
  EXPECT_GT(std::fabs(c.heading_rad), 1.0f);
}

TEST(PotentialField, StagnationByNoProgressStartsEscape) {
  PotentialField pf;
  // The robot does not move although the field is strong (e.g. pushing a wall): no 0.1 m in 3 s.
  const ObstaclePoint pts[] = {point_at(0.8f, 0.3f, kPiF / 6.0f)};
  FieldCommand c;
  for (int k = 0; k <= 160; ++k) {
    c = pf.update(Vec2(), 0.0f, Vec2(3.0f, 0.0f), pts, 1, static_cast<uint32_t>(k) * 20000u);
    if (k * 20 <= 3000) {
      EXPECT_EQ(c.mode, FieldMode::kAttract) << k;
    }
  }
  EXPECT_EQ(c.mode, FieldMode::kEscape);
  // The echo is on the left: it is kept on the left (follow_side +1), i.e. the robot turns right.
  EXPECT_EQ(c.follow_side, 1);
}

TEST(PotentialField, NoEscapeWithoutObstacles) {
  PotentialField pf;
  FieldCommand c;
  for (int k = 0; k <= 300; ++k) {
    c = pf.update(Vec2(), 0.0f, Vec2(3.0f, 0.0f), nullptr, 0, static_cast<uint32_t>(k) * 20000u);
    EXPECT_FALSE(c.escape_started);
  }
  EXPECT_EQ(c.mode, FieldMode::kAttract);
}

TEST(PotentialField, MemoryThinsAndForgets) {
  PotentialField pf;
  const ObstaclePoint same[] = {point_at(0.8f, 0.0f, 0.0f), point_at(0.81f, 0.01f, 0.0f)};
  pf.update(Vec2(), 0.0f, Vec2(3.0f, 0.0f), same, 2, 0);
  EXPECT_EQ(pf.memory_count(), 1);  // within 6 cm: one slot
  for (int i = 0; i < 40; ++i) {
    // 40 points 8 cm apart on a 0.8 m circle (inside memory_max_range_m).
    const float a = 0.1f * static_cast<float>(i + 1);
    const ObstaclePoint q[] = {point_at(0.8f * std::cos(a), 0.8f * std::sin(a), 0.0f)};
    pf.update(Vec2(), 0.0f, Vec2(3.0f, 0.0f), q, 1, static_cast<uint32_t>(i + 1) * 20000u);
  }
  EXPECT_EQ(pf.memory_count(), PotentialField::kMemorySize);  // full; the oldest were replaced
  pf.update(Vec2(), 0.0f, Vec2(3.0f, 0.0f), nullptr, 0, 11000000u);  // > 10 s later
  EXPECT_EQ(pf.memory_count(), 0);
}

TEST(PotentialField, SeedEscapeTurnsAwayFromNearestSonar) {
  PotentialField pf(potential_field_params(FieldVariant::kSeed));
  // A left-sonar echo ahead that cancels the attraction (K_LR/d = 0.72 at d = 5.6 cm): |f| < v_min,
  // so v_esc and phi - K_g * pi/6 = phi - pi/2 (away from the left).
  const ObstaclePoint pts[] = {point_at(0.0556f, 0.0f, kPiF / 6.0f)};
  const FieldCommand c = pf.update(Vec2(), 0.2f, Vec2(3.0f, 0.0f), pts, 1, 0);
  EXPECT_EQ(c.mode, FieldMode::kEscape);
  EXPECT_TRUE(c.escape_started);
  EXPECT_NEAR(c.speed_m_s, 0.55f, 1e-6f);
  EXPECT_NEAR(c.heading_rad, 0.2f - kPiF / 2.0f, 1e-5f);
  // The seed rule is memoryless: with the echo gone it attracts again at once.
  const FieldCommand d = pf.update(Vec2(), 0.2f, Vec2(3.0f, 0.0f), nullptr, 0, 20000);
  EXPECT_EQ(d.mode, FieldMode::kAttract);
  EXPECT_TRUE(d.escape_ended);
}

// ------------------------------------------------------------------ the three traps

struct TrapCase {
  const char* name;
  World (*world)();
  Vec2 target;
};

const TrapCase kTraps[] = {
    {"u_pocket", u_pocket, Vec2(3.5f, 0.0f)},
    {"wall", wall, Vec2(3.0f, 0.0f)},
    {"narrow_gap", narrow_gap, Vec2(3.0f, 0.0f)},
};

TEST(PotentialField, DefaultReachesTargetInEveryTrap) {
  // Several starts, so that success does not hinge on a symmetric set-up.
  const double starts[][3] = {{0.0, 0.0, 0.0}, {0.0, 0.17, 0.1}, {-0.3, -0.25, -0.2}};
  for (const TrapCase& trap : kTraps) {
    for (const auto& s : starts) {
      PotentialField pf;
      Robot r;
      r.x = s[0];
      r.y = s[1];
      r.yaw = s[2];
      const RunResult res = drive(&pf, trap.world(), r, trap.target, 180.0, trap.name);
      EXPECT_TRUE(res.reached) << trap.name << " from y=" << s[1] << ": stuck at (" << res.x << ", " << res.y
                               << "), " << res.final_distance_m << " m to go";
      EXPECT_GE(res.min_clearance_m, kBodyClearance) << trap.name << " from y=" << s[1];
      EXPECT_EQ(res.contacts, 0) << trap.name << " from y=" << s[1];
      EXPECT_GE(res.escapes, 1) << trap.name << ": the trap did not trap";
    }
  }
}

TEST(PotentialField, DefaultNeverSqueezesThroughTheNarrowGap) {
  PotentialField pf;
  Robot r;
  const RunResult res = drive(&pf, narrow_gap(), r, Vec2(3.0f, 0.0f), 180.0);
  ASSERT_TRUE(res.reached);
  EXPECT_GE(res.min_clearance_m, kBodyClearance);  // passing the 14 cm gap would give < 0.07 m
}

TEST(PotentialField, SeedGetsStuckInEveryTrap) {
  // Baseline: the seed's memoryless turn-away rule and uncut 1/d repulsion end up against the wall.
  for (const TrapCase& trap : kTraps) {
    PotentialField pf(potential_field_params(FieldVariant::kSeed));
    Robot r;
    const RunResult res = drive(&pf, trap.world(), r, trap.target, 180.0, trap.name);
    EXPECT_FALSE(res.reached) << trap.name;
    EXPECT_GT(res.final_distance_m, 1.0) << trap.name;
    EXPECT_GT(res.contacts, 0) << trap.name;
  }
}

TEST(PotentialField, DefaultSurvivesSonarNoiseInEveryTrap) {
  // Sonars fired in turn (each refreshed every 60 ms), 2 cm range noise, 10 % missed echoes.
  for (const TrapCase& trap : kTraps) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      std::mt19937 rng(seed);
      SonarNoise noise;
      noise.staggered = true;
      noise.range_sigma_m = 0.02;
      noise.dropout = 0.1;
      noise.rng = &rng;
      PotentialField pf;
      Robot r;
      r.y = 0.1 * static_cast<double>(seed) - 0.2;
      const RunResult res = drive(&pf, trap.world(), r, trap.target, 180.0, trap.name, noise);
      EXPECT_TRUE(res.reached) << trap.name << " seed " << seed;
      EXPECT_EQ(res.contacts, 0) << trap.name << " seed " << seed;
      EXPECT_GE(res.min_clearance_m, kBodyClearance) << trap.name << " seed " << seed;
    }
  }
}

TEST(PotentialField, DefaultEscapesHarderVariants) {
  // Deeper/narrower pocket (1 m wide: the phantom echoes of the cones make it look 0.66 m), a wider
  // pocket, a 4 m wall, an oblique wall, a thick wall, an off-centre 14 cm gap; both follow sides.
  struct Case {
    const char* name;
    World world;
    Vec2 target;
  };
  const Case cases[] = {
      {"deep_u", World{{seg(2.5f, -0.5f, 2.5f, 0.5f), seg(1.0f, 0.5f, 2.5f, 0.5f), seg(1.0f, -0.5f, 2.5f, -0.5f)}},
       Vec2(4.0f, 0.0f)},
      {"wide_u", World{{seg(2.0f, -1.0f, 2.0f, 1.0f), seg(1.4f, 1.0f, 2.0f, 1.0f), seg(1.4f, -1.0f, 2.0f, -1.0f)}},
       Vec2(3.5f, 0.3f)},
      {"long_wall", World{{seg(1.5f, -2.0f, 1.5f, 2.0f)}}, Vec2(3.0f, 0.5f)},
      {"oblique_wall", World{{seg(1.0f, -1.2f, 2.0f, 1.2f)}}, Vec2(3.0f, 0.0f)},
      {"thick_wall",
       World{{seg(1.5f, -1.0f, 1.5f, 1.0f), seg(1.5f, 1.0f, 1.8f, 1.0f), seg(1.8f, 1.0f, 1.8f, -1.0f),
              seg(1.8f, -1.0f, 1.5f, -1.0f)}},
       Vec2(3.2f, 0.0f)},
      {"offset_gap", World{{seg(1.5f, -1.5f, 1.5f, 0.23f), seg(1.5f, 0.37f, 1.5f, 1.5f)}}, Vec2(3.0f, 0.3f)},
  };
  const double starts[][3] = {{0.0, 0.0, 0.0}, {0.0, 0.4, 0.5}, {0.0, 0.0, 3.0}};
  for (const Case& c : cases) {
    for (const auto& s : starts) {
      for (int8_t side : {int8_t{1}, int8_t{-1}}) {
        PotentialFieldParams p;
        p.default_follow_side = side;
        PotentialField pf(p);
        Robot r;
        r.x = s[0];
        r.y = s[1];
        r.yaw = s[2];
        const RunResult res = drive(&pf, c.world, r, c.target, 180.0, c.name);
        EXPECT_TRUE(res.reached) << c.name << " start y=" << s[1] << " yaw=" << s[2] << " side " << int(side);
        EXPECT_EQ(res.contacts, 0) << c.name << " start y=" << s[1] << " yaw=" << s[2];
        EXPECT_LT(res.time_s, 60.0) << c.name << " start y=" << s[1] << " yaw=" << s[2];
      }
    }
  }
}

TEST(PotentialField, WideGapIsTakenWithoutEscape) {
  // A 0.6 m opening is passable: the field goes straight through and never calls it a trap.
  PotentialField pf;
  Robot r;
  const RunResult res = drive(&pf, World{{seg(1.5f, -1.5f, 1.5f, -0.3f), seg(1.5f, 0.3f, 1.5f, 1.5f)}}, r,
                              Vec2(3.0f, 0.0f), 60.0, "wide_gap");
  EXPECT_TRUE(res.reached);
  EXPECT_EQ(res.escapes, 0);
  EXPECT_EQ(res.contacts, 0);
  EXPECT_LT(res.time_s, 8.0);
}

TEST(PotentialField, DefaultReachesTargetInOpenField) {
  PotentialField pf;
  Robot r;
  r.yaw = 2.0;
  const RunResult res = drive(&pf, World{}, r, Vec2(2.0f, -1.0f), 30.0);
  EXPECT_TRUE(res.reached);
  EXPECT_LT(res.time_s, 8.0);
  EXPECT_LT(res.final_distance_m, 0.31);
}

// ------------------------------------------------------------------ fixed-point memory

namespace {
World shifted(const World& w, float dx, float dy) {
  World out;
  for (const Segment& s : w.walls) out.walls.push_back(seg(s.a.x + dx, s.a.y + dy, s.b.x + dx, s.b.y + dy));
  return out;
}
}  // namespace

TEST(PotentialField, MemoryPointsAreKeptToAMillimetre) {
  PotentialField pf;
  const ObstaclePoint pts[] = {point_at(0.3333f, -0.4444f, 0.0f), point_at(-0.7777f, 0.1234f, 0.0f)};
  pf.update(Vec2(0.01f, 0.02f), 0.0f, Vec2(3.0f, 0.0f), pts, 2, 0);
  ASSERT_EQ(pf.memory_count(), 2);
  for (uint8_t i = 0; i < 2; ++i) {
    Vec2 q;
    ASSERT_TRUE(pf.memory_point(i, &q));
    EXPECT_NEAR(q.x, pts[i].position_m.x, 0.0006f);
    EXPECT_NEAR(q.y, pts[i].position_m.y, 0.0006f);
  }
}

TEST(PotentialField, MemoryFollowsARobotFarFromTheOrigin) {
  // A GPS frame can put the robot hundreds of metres from its origin; the memory's anchor jumps
  // with it every 8 m without moving the points.
  PotentialField pf;
  const ObstaclePoint echo[] = {point_at(300.5f, -200.0f, 0.0f)};
  pf.update(Vec2(300.0f, -200.0f), 0.0f, Vec2(310.0f, -200.0f), echo, 1, 0);
  ASSERT_EQ(pf.memory_count(), 1);
  Vec2 q;
  for (float x : {305.0f, 308.5f, 309.0f}) {  // the last one re-bases the anchor
    pf.update(Vec2(x, -200.0f), 0.0f, Vec2(310.0f, -200.0f), nullptr, 0, 20000);
    ASSERT_EQ(pf.memory_count(), 1) << x;
    ASSERT_TRUE(pf.memory_point(0, &q));
    EXPECT_NEAR(q.x, 300.5f, 0.001f) << x;
    EXPECT_NEAR(q.y, -200.0f, 0.001f) << x;
  }
  pf.update(Vec2(330.0f, -200.0f), 0.0f, Vec2(340.0f, -200.0f), nullptr, 0, 40000);
  EXPECT_EQ(pf.memory_count(), 0);  // 29.5 m behind: dropped at the next re-base
}

TEST(PotentialField, DefaultEscapesAWallFarFromTheOrigin) {
  // The u-pocket and wall runs again 300 m out and 9 m before the wall, so that the anchor re-bases
  // with points in the memory.
  for (const TrapCase& trap : kTraps) {
    PotentialField pf;
    Robot r;
    r.x = 291.0;
    r.y = -200.0;
    const Vec2 target(trap.target.x + 300.0f, trap.target.y - 200.0f);
    const RunResult res = drive(&pf, shifted(trap.world(), 300.0f, -200.0f), r, target, 240.0, trap.name);
    EXPECT_TRUE(res.reached) << trap.name << ": stuck at (" << res.x << ", " << res.y << ")";
    EXPECT_EQ(res.contacts, 0) << trap.name;
    EXPECT_GE(res.escapes, 1) << trap.name;
  }
}

TEST(PotentialField, UpdateWithTheCallersCosSinIsTheSameStep) {
  PotentialField a, b;
  const World w = u_pocket();
  for (int k = 0; k < 150; ++k) {
    const double x = 0.01 * k, y = 0.1 * std::sin(0.05 * k), yaw = 0.3 * std::sin(0.07 * k);
    const std::vector<ObstaclePoint> pts = sonar_points(w, x, y, yaw);
    const Vec2 p(static_cast<float>(x), static_cast<float>(y));
    const float yf = static_cast<float>(yaw);
    const uint32_t t = static_cast<uint32_t>(k) * 20000u;
    const uint8_t n = static_cast<uint8_t>(pts.size());
    const FieldCommand ca = a.update(p, yf, Vec2(3.5f, 0.0f), pts.data(), n, t);
    const FieldCommand cb = b.update(p, yf, std::cos(yf), std::sin(yf), Vec2(3.5f, 0.0f), pts.data(), n, t);
    ASSERT_EQ(ca.mode, cb.mode) << k;
    ASSERT_EQ(ca.speed_m_s, cb.speed_m_s) << k;
    ASSERT_EQ(ca.heading_rad, cb.heading_rad) << k;
    ASSERT_EQ(ca.force_m_s.x, cb.force_m_s.x) << k;
  }
  EXPECT_GT(a.memory_count(), 10);
}

// ------------------------------------------------------------------ body-frame echoes

TEST(PotentialField, BodyEchoesGiveTheWorldEchoesCommands) {
  // The motor board hands over body-frame echoes; the world API converts to them. Over a drive
  // with random poses and echoes, both must decide the same (to float rounding) and remember the
  // same points (to the memory's 1 mm).
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (FieldVariant variant : {FieldVariant::kDefault, FieldVariant::kSeed}) {
    PotentialField world(rover::guidance::potential_field_params(variant));
    PotentialField body(rover::guidance::potential_field_params(variant));
    Vec2 p(0.3f, -0.2f);
    float yaw = 0.4f;
    const Vec2 target(4.0f, 1.5f);
    for (uint32_t k = 0; k < 400; ++k) {
      p += Vec2(0.01f + 0.005f * u(rng), 0.005f * u(rng));
      yaw = rover::math::wrap_angle_rad(yaw + 0.05f * u(rng));
      const float c = std::cos(yaw), s = std::sin(yaw);
      ObstaclePoint pts[3];
      rover::guidance::BodyEcho echoes[3];
      for (uint8_t i = 0; i < 3; ++i) {
        const float bearing = (static_cast<float>(i) - 1.0f) * 0.5235988f;
        const float range = 0.6f + 0.5f * u(rng);
        echoes[i].offset_m = Vec2(0.1f + range * std::cos(bearing), range * std::sin(bearing));
        echoes[i].bearing_rad = bearing;
        const Vec2& b = echoes[i].offset_m;
        pts[i] = point_at(p.x + c * b.x - s * b.y, p.y + s * b.x + c * b.y, bearing);
      }
      const uint32_t now_us = k * 20000u;
      const FieldCommand a = world.update(p, yaw, c, s, target, pts, 3, now_us);
      const FieldCommand b = body.update_body(p, yaw, c, s, target, echoes, 3, now_us);
      ASSERT_EQ(a.mode, b.mode) << k;
      EXPECT_NEAR(a.speed_m_s, b.speed_m_s, 1e-4f) << k;
      EXPECT_NEAR(rover::math::angle_diff_rad(a.heading_rad, b.heading_rad), 0.0f, 1e-4f) << k;
      EXPECT_NEAR(a.force_m_s.x, b.force_m_s.x, 1e-4f) << k;
      EXPECT_NEAR(a.force_m_s.y, b.force_m_s.y, 1e-4f) << k;
    }
    ASSERT_EQ(world.memory_count(), body.memory_count());
    for (uint8_t i = 0; i < PotentialField::kMemorySize; ++i) {
      Vec2 qa, qb;
      ASSERT_EQ(world.memory_point(i, &qa), body.memory_point(i, &qb));
      EXPECT_NEAR(qa.x, qb.x, 0.0011f);
      EXPECT_NEAR(qa.y, qb.y, 0.0011f);
    }
  }
}

TEST(PotentialField, BodyEchoMemoryIsKeptToAMillimetreAtAnyHeading) {
  // The memory rotates body offsets into the world with Q14 integers: check it against float.
  for (int deg = -180; deg < 180; deg += 7) {
    PotentialField pf;
    const float yaw = static_cast<float>(deg) * 0.01745329f;
    const float c = std::cos(yaw), s = std::sin(yaw);
    const Vec2 p(2.3456f, -1.2345f);
    rover::guidance::BodyEcho e[2];
    e[0].offset_m = Vec2(1.0789f, 0.3141f);  // within the 1.2 m remembered
    e[1].offset_m = Vec2(0.2718f, -0.9f);
    pf.update_body(p, yaw, c, s, Vec2(9.0f, 0.0f), e, 2, 0);
    ASSERT_EQ(pf.memory_count(), 2) << deg;
    for (uint8_t i = 0; i < 2; ++i) {
      const Vec2& b = e[i].offset_m;
      Vec2 q;
      ASSERT_TRUE(pf.memory_point(i, &q));
      EXPECT_NEAR(q.x, p.x + c * b.x - s * b.y, 0.0012f) << deg;
      EXPECT_NEAR(q.y, p.y + s * b.x + c * b.y, 0.0012f) << deg;
    }
  }
}

TEST(PotentialField, DeferredMemoryWorkDoesNotChangeTheCommands) {
  // The motor board runs the memory work in idle ticks; a caller that never does gets it done at
  // the start of the next update. Through the trap runs (escapes, memory in use) both must decide
  // exactly the same.
  for (const TrapCase& trap : kTraps) {
    PotentialField eager, lazy;
    Robot r_eager, r_lazy;
    uint32_t pieces = 0;
    const auto between = [&](PotentialField* pf) {
      ASSERT_TRUE(pf->deferred_pending());
      while (pf->deferred_step()) ++pieces;
      ASSERT_FALSE(pf->deferred_pending());
    };
    const RunResult a = drive(&eager, trap.world(), r_eager, trap.target, 60.0, nullptr, {}, between);
    const RunResult b = drive(&lazy, trap.world(), r_lazy, trap.target, 60.0);
    EXPECT_EQ(a.reached, b.reached) << trap.name;
    EXPECT_EQ(a.time_s, b.time_s) << trap.name;
    EXPECT_EQ(a.final_distance_m, b.final_distance_m) << trap.name;
    EXPECT_GT(pieces, 100u) << trap.name;  // two pieces per update: upkeep, then the summary
  }
}
