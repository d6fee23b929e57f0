// SPDX-License-Identifier: MIT
// Closed-loop SITL runs: the real boards (rover::app) against the plant, the synthetic sensors
// and the link. Covers determinism, reaching a target, and issue 5's "Faults" requirements for the
// link: failsafe within 100 ms of a blackout and resume after it, and never acting on corrupted frames.
#include "sim/sitl/stepper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using rover::link::MotorDirection;
using rover::sim::Box;
using rover::sim::FrictionModel;
using rover::sim::LinkWindow;
using rover::sim::SimConfig;
using rover::sim::SimEvent;
using rover::sim::SimResult;
using rover::sim::Stepper;

namespace {

SimConfig target_config(double target_x_m, double duration_s) {
  SimConfig c;
  c.duration_s = duration_s;
  c.friction = FrictionModel::kTable;
  c.seed = 11;
  c.board.mode = rover::link::Mode::kTarget;
  c.board.target_x_m = static_cast<float>(target_x_m);
  c.board.target_y_m = 0.0f;
  return c;
}

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

const SimEvent* first_event(const SimResult& r, const std::string& kind, double after_s = -1.0) {
  for (const SimEvent& e : r.events) {
    if (e.kind == kind && e.t_s >= after_s) return &e;
  }
  return nullptr;
}

bool braked(const SimResult& r, std::size_t i) {
  return r.dir_left[i] == static_cast<std::uint8_t>(MotorDirection::kBrake) &&
         r.dir_right[i] == static_cast<std::uint8_t>(MotorDirection::kBrake) && r.pwm_left[i] == 0 &&
         r.pwm_right[i] == 0;
}

bool driving_forward(const SimResult& r, std::size_t i) {
  return r.dir_left[i] == static_cast<std::uint8_t>(MotorDirection::kForward) &&
         r.dir_right[i] == static_cast<std::uint8_t>(MotorDirection::kForward) &&
         (r.pwm_left[i] > 0 || r.pwm_right[i] > 0);
}

}  // namespace

TEST(Sitl, RejectsBadConfig) {
  SimConfig c;
  c.duration_s = -1.0;
  EXPECT_THROW(Stepper s(c), std::invalid_argument);
  c = SimConfig();
  c.physics_dt_s = 0.002;  // coarser than the boards' 1 ms loop
  EXPECT_THROW(Stepper s(c), std::invalid_argument);
  c = SimConfig();
  c.link.frame_loss_rate = 2.0;
  EXPECT_THROW(Stepper s(c), std::invalid_argument);
  c = SimConfig();
  c.plant.mass_kg = -1.0;
  EXPECT_THROW(Stepper s(c), std::invalid_argument);
}

TEST(Sitl, WorldTargetIsRelativeToTheStartPose) {
  SimConfig c = target_config(2.0, 1.0);
  c.board.target_y_m = 1.0f;
  c.initial.x_m = 1.0;
  c.initial.y_m = -1.0;
  c.initial.yaw_rad = 0.5 * 3.14159265358979323846;
  double x = 0.0, y = 0.0;
  rover::sim::world_target_m(c, &x, &y);
  EXPECT_NEAR(x, 0.0, 1e-12);  // 2 m ahead (north) and 1 m left (west) of (1, -1)
  EXPECT_NEAR(y, 1.0, 1e-12);
}

TEST(Sitl, SameSeedSameRunBitForBit) {
  SimConfig c = target_config(3.0, 6.0);
  c.world.boxes.push_back(Box{1.5, 0.3, 0.3, 0.4, 0.2});
  c.link.byte_error_rate = 0.01;
  c.link.frame_loss_rate = 0.02;
  const SimResult a = rover::sim::run(c);
  const SimResult b = rover::sim::run(c);
  ASSERT_GT(a.t_s.size(), 100u);
  EXPECT_TRUE(same_bits(a.t_s, b.t_s));
  EXPECT_TRUE(same_bits(a.x_m, b.x_m));
  EXPECT_TRUE(same_bits(a.y_m, b.y_m));
  EXPECT_TRUE(same_bits(a.yaw_rad, b.yaw_rad));
  EXPECT_TRUE(same_bits(a.v_left_m_s, b.v_left_m_s));
  EXPECT_TRUE(same_bits(a.est_x_m, b.est_x_m));
  EXPECT_TRUE(same_bits(a.est_yaw_rad, b.est_yaw_rad));
  EXPECT_TRUE(same_bits(a.pwm_left, b.pwm_left));
  EXPECT_TRUE(same_bits(a.pwm_right, b.pwm_right));
  EXPECT_TRUE(same_bits(a.clearance_m, b.clearance_m));
  EXPECT_TRUE(same_bits(a.gyro_rate_rad_s, b.gyro_rate_rad_s));
  EXPECT_TRUE(same_bits(a.fused_yaw_rad, b.fused_yaw_rad));
  EXPECT_TRUE(same_bits(a.sonar_middle_m, b.sonar_middle_m));  // NaN payloads included
  EXPECT_EQ(a.log_lines, b.log_lines);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].kind, b.events[i].kind);
    EXPECT_EQ(a.events[i].t_s, b.events[i].t_s);
  }
  EXPECT_EQ(a.counters.frames_corrupted, b.counters.frames_corrupted);
  EXPECT_EQ(a.counters.frames_rejected, b.counters.frames_rejected);
  EXPECT_GT(a.counters.frames_corrupted, 0u);

  // A different seed gives a different run (the noise is really drawn from the seed).
  c.seed = 12;
  const SimResult d = rover::sim::run(c);
  EXPECT_FALSE(same_bits(a.x_m, d.x_m));
}

TEST(Sitl, ReachesATargetTwoMetresAhead) {
  SimConfig c = target_config(2.0, 30.0);
  const SimResult r = rover::sim::run(c);
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.collided);
  EXPECT_EQ(r.end_reason, "reached");
  EXPECT_LT(r.reached_time_s, 15.0);  // 2 m at the cruise speed, plus the start-up
  EXPECT_LT(std::hypot(r.x_m.back() - 2.0, r.y_m.back()), c.target_tolerance_m);
  EXPECT_NEAR(r.end_time_s, r.reached_time_s + c.stop_after_reached_s, 2e-3);
  EXPECT_EQ(r.counters.collisions, 0u);
  EXPECT_EQ(r.counters.failsafe_events, 0u);
  EXPECT_EQ(r.counters.frames_rejected, 0u);
  EXPECT_EQ(r.counters.frames_lost, 0u);
  EXPECT_GT(r.counters.control_steps, 100u);
  // The board's dead-reckoned pose follows the truth on a short straight run.
  EXPECT_LT(std::hypot(r.est_x_m.back() - r.x_m.back(), r.est_y_m.back() - r.y_m.back()), 0.2);
  // The SD log: the header, then one row per 50 ms.
  ASSERT_GT(r.log_lines.size(), 2u);
  EXPECT_EQ(r.log_lines[0].rfind("t_ms,", 0), 0u);
  EXPECT_NEAR(static_cast<double>(r.log_lines.size() - 1), r.end_time_s / 0.05, 2.0);
  // Every sample recorded on the 20 ms grid, and the final state at the end.
  EXPECT_NEAR(r.t_s[1] - r.t_s[0], 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(r.t_s.back(), r.end_time_s);
}

TEST(Sitl, BlackoutBrakesWithin100msAndDrivesAgainAfter) {
  SimConfig c = target_config(6.0, 6.0);
  c.record_period_s = 0.0;  // every board tick (1 ms)
  const double start_s = 2.0, end_s = 2.5;
  c.link.blackouts.push_back(LinkWindow{start_s, end_s});
  const SimResult r = rover::sim::run(c);
  ASSERT_EQ(r.end_reason, "duration");

  const SimEvent* entered = first_event(r, "failsafe_entered");
  ASSERT_NE(entered, nullptr);
  EXPECT_GE(entered->t_s, start_s);
  EXPECT_LE(entered->t_s, start_s + 0.1);
  const SimEvent* left = first_event(r, "failsafe_left", start_s);
  ASSERT_NE(left, nullptr);
  EXPECT_GE(left->t_s, end_s);
  EXPECT_LE(left->t_s, end_s + 0.1);  // two 20 ms frames to resume
  EXPECT_EQ(r.counters.failsafe_events, 1u);
  EXPECT_GT(r.link_to_motor.blacked_out, 20u);
  EXPECT_NE(first_event(r, "link_blackout_start"), nullptr);
  EXPECT_NE(first_event(r, "link_blackout_end"), nullptr);

  bool drove_before = false, drove_after = false;
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    const double t = r.t_s[i];
    if (t > start_s - 0.5 && t < start_s) drove_before = drove_before || driving_forward(r, i);
    if (t >= start_s + 0.1 && t < end_s) {
      ASSERT_TRUE(braked(r, i)) << "t=" << t;
      ASSERT_EQ(r.failsafe[i], 1u) << "t=" << t;
    }
    if (t > end_s + 0.1 && t < end_s + 0.5) drove_after = drove_after || driving_forward(r, i);
  }
  EXPECT_TRUE(drove_before);
  EXPECT_TRUE(drove_after);
  // Braked for 0.4 s: the robot is (nearly) stopped at the end of the blackout.
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    if (std::fabs(r.t_s[i] - (end_s - 0.001)) < 5e-4) {
      EXPECT_LT(std::fabs(r.v_left_m_s[i]) + std::fabs(r.v_right_m_s[i]), 0.05);
    }
  }
}

TEST(Sitl, CorruptionFivePercentIsRejectedWithoutCollision) {
  SimConfig c = target_config(4.0, 40.0);
  c.world.boxes.push_back(Box{2.0, 0.0, 0.3, 0.4, 0.0});
  c.link.byte_error_rate = 0.05;
  const SimResult r = rover::sim::run(c);
  // 1 - 0.95^31 = 80 % of the frames arrive damaged; the boards' checks must throw them out.
  EXPECT_GT(r.counters.frames_corrupted, 500u);
  EXPECT_GT(r.counters.frames_rejected, 400u);
  EXPECT_GT(r.counters.rejected_bad_crc, 400u);
  EXPECT_GT(r.counters.status_rejected, 100u);
  EXPECT_EQ(r.counters.collisions, 0u);
  EXPECT_FALSE(r.collided);
  EXPECT_TRUE(r.reached);
  // The failsafe trips whenever 100 ms pass without an intact frame, and releases again.
  EXPECT_GT(r.counters.failsafe_events, 5u);
  // The stepper counts damaged frames a board accepted. The CRC-16 (HD 5 up to 32 bytes) catches
  // every error of up to 4 bits and every burst up to 16 bits, and passes ~7e-6 of the remaining
  // multi-byte patterns: ~0.01 expected in this run (CRC-8 passed ~1 in 500 corrupted frames).
  EXPECT_EQ(r.counters.corrupted_accepted, 0u);
}

TEST(Sitl, WithoutCorruptionNothingIsRejected) {
  SimConfig c = target_config(4.0, 10.0);
  c.link.frame_loss_rate = 0.1;  // lost frames are gaps, not rejects
  const SimResult r = rover::sim::run(c);
  EXPECT_GT(r.counters.frames_lost, 20u);
  EXPECT_EQ(r.counters.frames_rejected, 0u);
  EXPECT_EQ(r.counters.frames_corrupted, 0u);
  EXPECT_EQ(r.counters.corrupted_accepted, 0u);
}

TEST(Sitl, LineModeCollidesWithABoxOnTheTape) {
  // The line follower ignores obstacles: the footprint check must see the contact and stop.
  SimConfig c;
  c.duration_s = 20.0;
  c.friction = FrictionModel::kTable;
  c.board.mode = rover::link::Mode::kLine;
  rover::sim::TapePath tape;
  tape.points = {{-0.2, 0.0}, {4.0, 0.0}};
  c.world.tapes.push_back(tape);
  c.world.boxes.push_back(Box{1.2, 0.0, 0.2, 0.4, 0.0});
  const SimResult r = rover::sim::run(c);
  EXPECT_TRUE(r.collided);
  EXPECT_EQ(r.counters.collisions, 1u);
  EXPECT_EQ(r.end_reason, "collision");
  EXPECT_NEAR(r.x_m.back(), 1.2 - 0.1 - 0.125, 0.05);  // front of the footprint at the box face
  EXPECT_NE(first_event(r, "collision"), nullptr);
  EXPECT_TRUE(std::isnan(r.target_distance_m.back()));
  EXPECT_LT(r.tape_distance_m.back(), 0.05);
}

TEST(Sitl, AdvanceInChunksEqualsOneRun) {
  SimConfig c = target_config(2.0, 3.0);
  Stepper s(c);
  double t = 0.0;
  while (s.advance(t += 0.37)) {
    EXPECT_NEAR(s.time_s(), std::min(t, 3.0), 1e-9);
  }
  EXPECT_TRUE(s.finished());
  const SimResult a = s.take_result();
  const SimResult b = rover::sim::run(c);
  EXPECT_TRUE(same_bits(a.x_m, b.x_m));
  EXPECT_TRUE(same_bits(a.est_yaw_rad, b.est_yaw_rad));
}

TEST(Sitl, CollisionEpisodesMatchAStepByStepFootprintCheck) {
  // The stepper skips the overlap test while the clearance cannot have been used up; checking the
  // footprint after every 1 ms step by hand must find the same contacts at the same times.
  SimConfig c;
  c.duration_s = 8.0;
  c.friction = FrictionModel::kTable;
  c.board.mode = rover::link::Mode::kLine;
  c.stop_on_collision = false;
  rover::sim::TapePath tape;
  tape.points = {{-0.2, 0.0}, {6.0, 0.0}};
  c.world.tapes.push_back(tape);
  c.world.boxes.push_back(Box{1.0, 0.0, 0.2, 0.4, 0.3});
  c.world.circles.push_back(rover::sim::Circle{2.0, 0.1, 0.05});
  c.world.walls.push_back(rover::sim::Wall{2.8, -0.5, 2.8, 0.5});
  Stepper s(c);
  std::vector<double> expected;
  bool inside = false;
  double t = 0.0;
  while (s.advance(t += 0.001)) {
    const auto& p = s.plant().state();
    const bool hit = c.world.collides(p.x_m, p.y_m, p.yaw_rad, c.robot_length_m, c.robot_width_m);
    if (hit && !inside) expected.push_back(s.time_s());
    inside = hit;
  }
  const SimResult& r = s.result();
  std::vector<double> got;
  for (const SimEvent& e : r.events) {
    if (e.kind == "collision") got.push_back(e.t_s);
  }
  ASSERT_GE(expected.size(), 2u);  // the line follower drives through all three
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-9);
  EXPECT_EQ(r.counters.collisions, expected.size());
}
