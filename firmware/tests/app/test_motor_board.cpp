// SPDX-License-Identifier: MIT
#include "rover/app/motor_board.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "app/board_harness.h"
#include "rover/app/sensor_board.h"
#include "rover/link/frame_codec.h"
#include "rover/sensing/sonar.h"

using rover::app::BoardConfig;
using rover::app::MotorBoard;
using rover::app::MotorInputs;
using rover::app::MotorOutputs;
namespace rlink = rover::link;
namespace app = rover::app;

namespace {

/// Sensor frames of a robot moving at given tread speeds, one per 20 ms of sender clock.
struct Stream {
  uint8_t seq{0};
  uint32_t t_ms{1000};
  double ticks_left{0.0};
  double ticks_right{0.0};
  double yaw_rad{0.0};
  uint8_t line_code{0};

  rlink::SensorFrame next(double v_left_m_s = 0.0, double v_right_m_s = 0.0, uint32_t dt_ms = 20) {
    const double dt = dt_ms * 1e-3;
    t_ms += dt_ms;
    ticks_left += v_left_m_s * dt / harness::edge_m();
    ticks_right += v_right_m_s * dt / harness::edge_m();
    const double w = (v_right_m_s - v_left_m_s) / (1.9 * 0.131);
    yaw_rad = std::remainder(yaw_rad + w * dt, 2.0 * M_PI);
    rlink::SensorFrame f;
    f.seq = seq++;
    f.t_ms = t_ms;
    f.v_left_m_s = static_cast<float>(v_left_m_s);
    f.v_right_m_s = static_cast<float>(v_right_m_s);
    f.ticks_left = static_cast<int16_t>(static_cast<uint16_t>(std::lround(ticks_left) & 0xFFFF));
    f.ticks_right = static_cast<int16_t>(static_cast<uint16_t>(std::lround(ticks_right) & 0xFFFF));
    f.yaw_rate_rad_s = static_cast<float>(w);
    f.yaw_rad = static_cast<float>(yaw_rad);
    f.compass_yaw_rad = f.yaw_rad;
    f.gyro_valid = true;
    f.compass_valid = true;
    f.line_code = line_code;
    return f;
  }
};

const MotorOutputs& send(MotorBoard* board, uint32_t now_us, const rlink::SensorFrame& f) {
  return board->tick(now_us, harness::frames_input({harness::encode(f)}));
}

const MotorOutputs& idle(MotorBoard* board, uint32_t now_us) { return board->tick(now_us, MotorInputs()); }

rlink::StatusFrame status_of(const MotorOutputs& out) {
  rlink::StatusFrame s;
  EXPECT_EQ(rlink::decode_status_frame(out.status_frame, out.status_frame_size, &s), rlink::DecodeStatus::kOk);
  return s;
}

bool driving_forward(const MotorOutputs& out) {
  return out.left.direction == rlink::MotorDirection::kForward &&
         out.right.direction == rlink::MotorDirection::kForward && out.left.pwm > 0 && out.right.pwm > 0;
}

bool braked(const MotorOutputs& out) {
  return out.left.direction == rlink::MotorDirection::kBrake && out.right.direction == rlink::MotorDirection::kBrake &&
         out.left.pwm == 0 && out.right.pwm == 0;
}

/// A board that has been driving towards the default target (4 m ahead) for `frames` frames; the
/// last valid frame arrived at *t_us.
MotorBoard driving_board(Stream* s, uint32_t* t_us, int frames = 10, const BoardConfig& cfg = BoardConfig()) {
  MotorBoard board(cfg);
  uint32_t t = 0;
  for (int i = 0; i < frames; ++i) {
    t += 20000;
    send(&board, t, s->next());
  }
  *t_us = t;
  return board;
}

}  // namespace

TEST(MotorBoard, StartsBrakedInFailsafe) {
  MotorBoard board;
  const MotorOutputs& out = idle(&board, 0);
  EXPECT_TRUE(out.failsafe);
  EXPECT_TRUE(braked(out));
  EXPECT_FALSE(out.events.failsafe_entered);  // not an event: it never drove
  EXPECT_FALSE(board.started());
  EXPECT_TRUE(status_of(out).failsafe);
}

TEST(MotorBoard, StraightAheadTargetGivesForwardPwmOnBothSides) {
  MotorBoard board;
  Stream s;
  const MotorOutputs& first = send(&board, 20000, s.next());
  EXPECT_TRUE(first.failsafe);  // one frame is not yet a link
  EXPECT_TRUE(braked(first));
  const MotorOutputs& second = send(&board, 40000, s.next());
  EXPECT_FALSE(second.failsafe);
  EXPECT_TRUE(second.events.failsafe_left);
  uint32_t t = 40000;
  for (int i = 0; i < 10; ++i) {
    t += 20000;
    const MotorOutputs& out = send(&board, t, s.next());
    ASSERT_TRUE(out.control_ran);
    ASSERT_TRUE(driving_forward(out)) << i;
    EXPECT_NEAR(out.left.pwm, out.right.pwm, 2) << i;  // straight: no turn wanted
  }
  EXPECT_NEAR(board.target_m().x, 4.0f, 1e-5f);
  EXPECT_NEAR(board.target_m().y, 0.0f, 1e-5f);
  const rlink::StatusFrame st = status_of(board.outputs());
  EXPECT_FALSE(st.failsafe);
  EXPECT_GT(st.v_cmd_m_s, 0.1f);
  EXPECT_EQ(st.dir_left, rlink::MotorDirection::kForward);
  EXPECT_NEAR(st.target_x_m, 4.0f, 0.01f);
  EXPECT_EQ(st.guidance_state, static_cast<uint8_t>(rover::guidance::FieldMode::kAttract));
  EXPECT_EQ(st.ack_seq, static_cast<uint8_t>(s.seq - 1));
}

TEST(MotorBoard, TargetOnTheLeftTurnsLeft) {
  BoardConfig cfg;
  cfg.target_x_m = 0.5f;
  cfg.target_y_m = 3.0f;
  MotorBoard board(cfg);
  Stream s;
  uint32_t t = 0;
  for (int i = 0; i < 5; ++i) send(&board, t += 20000, s.next());
  const MotorOutputs& out = board.outputs();
  // CCW turn: the right tread faster than the left (or the left backwards).
  const int left = out.left.direction == rlink::MotorDirection::kBackward ? -out.left.pwm : out.left.pwm;
  const int right = out.right.direction == rlink::MotorDirection::kBackward ? -out.right.pwm : out.right.pwm;
  EXPECT_GT(right, left);
  EXPECT_GT(board.last_control().yaw_rate_cmd_rad_s, 0.5f);
}

TEST(MotorBoard, FailsafeBrakesJustAfter100ms) {
  Stream s;
  uint32_t t0 = 0;
  MotorBoard board = driving_board(&s, &t0);
  ASSERT_TRUE(driving_forward(board.outputs()));
  // 99 ms after the last valid frame: still driving on the last command.
  const MotorOutputs& at99 = idle(&board, t0 + 99000);
  EXPECT_FALSE(at99.failsafe);
  EXPECT_TRUE(driving_forward(at99));
  EXPECT_FALSE(at99.events.failsafe_entered);
  EXPECT_TRUE(driving_forward(idle(&board, t0 + 100000)));  // "more than" 100 ms
  // 101 ms: braked.
  const MotorOutputs& at101 = idle(&board, t0 + 101000);
  EXPECT_TRUE(at101.failsafe);
  EXPECT_TRUE(braked(at101));
  EXPECT_TRUE(at101.events.failsafe_entered);
  EXPECT_TRUE(at101.status_fresh);
  EXPECT_TRUE(status_of(at101).failsafe);
  const MotorOutputs& later = idle(&board, t0 + 500000);
  EXPECT_TRUE(braked(later));
  EXPECT_FALSE(later.events.failsafe_entered);  // once per outage
}

TEST(MotorBoard, FailsafeResumesAfterValidFramesReturn) {
  Stream s;
  uint32_t t0 = 0;
  MotorBoard board = driving_board(&s, &t0);
  idle(&board, t0 + 300000);
  ASSERT_TRUE(board.failsafe());
  const MotorOutputs& one = send(&board, t0 + 320000, s.next(0.0, 0.0, 300));
  EXPECT_TRUE(one.failsafe);
  EXPECT_TRUE(braked(one));
  const MotorOutputs& two = send(&board, t0 + 340000, s.next());
  EXPECT_FALSE(two.failsafe);
  EXPECT_TRUE(two.events.failsafe_left);
  EXPECT_TRUE(driving_forward(two));
}

TEST(MotorBoard, SparseFramesDoNotResume) {
  // One valid frame every 150 ms: each arrives after the timeout, so the link never counts as back.
  Stream s;
  uint32_t t0 = 0;
  MotorBoard board = driving_board(&s, &t0);
  for (int i = 1; i <= 10; ++i) {
    const uint32_t t = t0 + 150000u * static_cast<uint32_t>(i);
    idle(&board, t - 1000);
    const MotorOutputs& out = send(&board, t, s.next(0.0, 0.0, 150));
    EXPECT_TRUE(out.failsafe) << i;
    EXPECT_TRUE(braked(out)) << i;
  }
}

TEST(MotorBoard, CorruptedFrameIsNeverActedOn) {
  Stream s;
  uint32_t t0 = 0;
  const MotorBoard base = driving_board(&s, &t0);
  // A frame that, if used, would change the pose and the command: a hard left turn and 0.5 m of ticks.
  Stream turned = s;
  turned.ticks_left += 100.0;
  turned.yaw_rad = 2.0;
  const std::vector<uint8_t> good = harness::encode(turned.next(0.2, 0.9));
  ASSERT_EQ(good.size(), rlink::kSensorFrameSize);
  const auto ref_pose = base.pose();
  for (size_t byte = 0; byte < good.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      MotorBoard board = base;
      std::vector<uint8_t> bad = good;
      bad[byte] = static_cast<uint8_t>(bad[byte] ^ (1u << bit));
      const uint32_t rejected_before = board.link().counters().rejected();
      const MotorOutputs& out = board.tick(t0 + 20000, harness::frames_input({bad}));
      EXPECT_FALSE(out.control_ran) << byte << ":" << bit;
      EXPECT_EQ(board.link().counters().rejected(), rejected_before + 1) << byte << ":" << bit;
      EXPECT_EQ(board.control_steps(), base.control_steps());
      EXPECT_EQ(out.left.pwm, base.outputs().left.pwm);
      EXPECT_EQ(out.right.pwm, base.outputs().right.pwm);
      EXPECT_EQ(board.pose().x_m, ref_pose.x_m);
      EXPECT_EQ(board.pose().yaw_rad, ref_pose.yaw_rad);
      // Nor does it keep the link alive: the failsafe still comes 100 ms after the last good frame.
      board.tick(t0 + 60000, harness::frames_input({bad}));
      EXPECT_TRUE(braked(board.tick(t0 + 101000, harness::frames_input({bad})))) << byte << ":" << bit;
    }
  }
  // The intact frame is used.
  MotorBoard board = base;
  EXPECT_TRUE(board.tick(t0 + 20000, harness::frames_input({good})).control_ran);
}

TEST(MotorBoard, OnlyCorruptedFramesNeverLeaveFailsafe) {
  MotorBoard board;
  Stream s;
  for (int i = 1; i <= 100; ++i) {
    std::vector<uint8_t> f = harness::encode(s.next());
    f[static_cast<size_t>(i) % f.size()] ^= static_cast<uint8_t>(1u << (i % 8));
    const MotorOutputs& out = board.tick(static_cast<uint32_t>(i) * 20000u, harness::frames_input({f}));
    ASSERT_TRUE(out.failsafe);
    ASSERT_TRUE(braked(out));
  }
  EXPECT_EQ(board.link().counters().ok, 0u);
  EXPECT_EQ(board.link().counters().rejected(), 100u);
  EXPECT_FALSE(board.started());
}

TEST(MotorBoard, WrongLengthTypeAndDuplicatesAreNotUsed) {
  Stream s;
  uint32_t t0 = 0;
  MotorBoard board = driving_board(&s, &t0);
  const uint32_t steps = board.control_steps();
  std::vector<uint8_t> longer = harness::encode(s.next());
  longer.resize(40, 0);  // longer than any frame
  board.tick(t0 + 5000, harness::frames_input({longer}));
  EXPECT_EQ(board.link().counters().bad_length, 1u);
  rlink::StatusFrame echo;  // our own frame type coming back
  board.tick(t0 + 6000, harness::frames_input({harness::encode(echo)}));
  EXPECT_EQ(board.link().counters().bad_type, 1u);
  board.tick(t0 + 7000, harness::frames_input({std::vector<uint8_t>()}));
  EXPECT_EQ(board.link().counters().bad_length, 2u);
  EXPECT_EQ(board.control_steps(), steps);
  // A repeated frame (same sequence number) is counted once and not integrated twice.
  const std::vector<uint8_t> f = harness::encode(s.next(0.5, 0.5));
  board.tick(t0 + 20000, harness::frames_input({f}));
  board.tick(t0 + 25000, harness::frames_input({f}));
  EXPECT_EQ(board.control_steps(), steps + 1);
  EXPECT_EQ(board.link().counters().duplicates, 1u);
  // Inputs refuse a fifth frame per tick.
  MotorInputs in;
  for (uint8_t i = 0; i < MotorInputs::kMaxFrames; ++i) EXPECT_TRUE(in.add_frame(f.data(), f.size()));
  EXPECT_FALSE(in.add_frame(f.data(), f.size()));
}

TEST(MotorBoard, OdometryIntegratesTheTickCounts) {
  MotorBoard board;
  Stream s;
  s.yaw_rad = M_PI / 2;  // facing North
  uint32_t t = 0;
  for (int i = 0; i < 101; ++i) send(&board, t += 20000, s.next(0.5, 0.5));  // 2 s after the first
  const auto p = board.pose();
  EXPECT_NEAR(p.x_m, 0.0f, 0.01f);
  EXPECT_NEAR(p.y_m, 1.0f, 0.01f);  // tick quantisation: 5.3 mm
  EXPECT_NEAR(p.yaw_rad, static_cast<float>(M_PI / 2), 1e-3f);
  // The relative target rotates with the start heading: 4 m ahead of a north-facing start.
  EXPECT_NEAR(board.target_m().x, 0.0f, 1e-4f);
  EXPECT_NEAR(board.target_m().y, 4.0f, 1e-4f);
}

TEST(MotorBoard, TickCounterJumpIsNotIntegrated) {
  MotorBoard board;
  Stream s;
  uint32_t t = 0;
  for (int i = 0; i < 5; ++i) send(&board, t += 20000, s.next());
  s.ticks_left += 5000;  // the sensor board restarted its counters
  s.ticks_right -= 7000;
  send(&board, t += 20000, s.next());
  EXPECT_NEAR(board.pose().x_m, 0.0f, 1e-6f);
  // After a long gap on the sender's clock the difference is not trusted either.
  s.ticks_left += 100;
  s.ticks_right += 100;
  send(&board, t += 20000, s.next(0.0, 0.0, 400));
  EXPECT_NEAR(board.pose().x_m, 0.0f, 1e-6f);
  send(&board, t += 20000, s.next(0.5, 0.5));
  EXPECT_GT(board.pose().x_m, 0.005f);
}

TEST(MotorBoard, SeedOdometryPeriodPredictsEvery25Frames) {
  app::MotorBoardParams p;
  p.odometry_every_frames = 25;
  MotorBoard board(BoardConfig(), p);
  Stream s;
  uint32_t t = 0;
  send(&board, t += 20000, s.next(0.5, 0.5));
  for (int i = 0; i < 24; ++i) send(&board, t += 20000, s.next(0.5, 0.5));
  EXPECT_EQ(board.pose().x_m, 0.0f);
  send(&board, t += 20000, s.next(0.5, 0.5));
  EXPECT_NEAR(board.pose().x_m, 0.25f, 0.01f);
}

TEST(MotorBoard, GpsFramesAreUsedOutdoorsOnly) {
  BoardConfig cfg;
  cfg.observer = rlink::ObserverKind::kKalman;
  rover::sensing::GeodeticConverter geo;
  const rover::sensing::GeoPoint east5 = geo.to_geodetic(rover::math::Vec2(5.0f, 0.0f));
  rlink::GpsFrame g;
  g.lat_e7 = east5.lat_e7;
  g.lon_e7 = east5.lon_e7;
  g.quality = 1;
  g.satellites = 9;
  g.hdop = 0.8f;
  for (app::Environment env : {app::Environment::kIndoor, app::Environment::kOutdoor}) {
    cfg.environment = env;
    MotorBoard board(cfg);
    Stream s;
    uint32_t t = 0;
    for (int i = 0; i < 3; ++i) send(&board, t += 20000, s.next());
    g.seq = s.seq++;
    board.tick(t += 1000, harness::frames_input({harness::encode(g)}));
    if (env == app::Environment::kIndoor) {
      EXPECT_EQ(board.gps_fixes_used(), 0u);
      EXPECT_EQ(board.pose().x_m, 0.0f);
    } else {
      EXPECT_EQ(board.gps_fixes_used(), 1u);
      EXPECT_GT(board.pose().x_m, 4.0f);  // initial sigma 10 m vs GPS 2 m: mostly the fix
    }
  }
}

TEST(MotorBoard, GpsTargetIsProjectedAboutTheOrigin) {
  BoardConfig cfg;
  cfg.target_kind = app::TargetKind::kGps;
  rover::sensing::GeodeticConverter geo;
  const rover::sensing::GeoPoint p = geo.to_geodetic(rover::math::Vec2(-3.0f, 12.0f));
  cfg.target_lat_e7 = p.lat_e7;
  cfg.target_lon_e7 = p.lon_e7;
  MotorBoard board(cfg);
  Stream s;
  send(&board, 20000, s.next());
  EXPECT_NEAR(board.target_m().x, -3.0f, 0.02f);
  EXPECT_NEAR(board.target_m().y, 12.0f, 0.02f);
}

TEST(MotorBoard, TargetReachedStopsWithAnEvent) {
  BoardConfig cfg;
  cfg.target_x_m = 0.1f;  // inside d_min = 0.3 m
  MotorBoard board(cfg);
  Stream s;
  bool reached = false;
  uint32_t t = 0;
  for (int i = 0; i < 5; ++i) {
    const MotorOutputs& out = send(&board, t += 20000, s.next());
    reached = reached || out.events.target_reached;
    if (!out.failsafe) {
      EXPECT_TRUE(braked(out));
    }
  }
  EXPECT_TRUE(reached);
  EXPECT_EQ(board.guidance_state(), static_cast<uint8_t>(rover::guidance::FieldMode::kReached));
}

TEST(MotorBoard, LcdShowsModeStateAndDistance) {
  MotorBoard board;
  const MotorOutputs& boot = idle(&board, 0);
  ASSERT_TRUE(boot.lcd_fresh);
  EXPECT_EQ(std::strlen(boot.lcd_line1), 16u);
  EXPECT_EQ(std::strlen(boot.lcd_line2), 16u);
  EXPECT_EQ(std::string(boot.lcd_line1), "TGT DR FAILSAFE ");
  EXPECT_FALSE(idle(&board, 100000).lcd_fresh);  // 4 Hz
  Stream s;
  uint32_t t = 100000;
  int updates = 0;
  // The loop ticks between frames too: the display is refreshed in such a tick, never in one that
  // ran the control step.
  for (int i = 0; i < 19; ++i) {
    EXPECT_FALSE(send(&board, t += 20000, s.next()).lcd_fresh) << t;
    updates += idle(&board, t + 1000).lcd_fresh ? 1 : 0;
  }
  EXPECT_EQ(updates, 1);  // the 250 ms slot, in the idle tick at 261 ms
  EXPECT_FALSE(send(&board, 500000, s.next()).lcd_fresh);  // the 500 ms slot ...
  const MotorOutputs& out = idle(&board, 501000);           // ... one loop pass later
  ASSERT_TRUE(out.lcd_fresh);
  EXPECT_EQ(std::string(out.lcd_line1), "TGT DR attract  ");
  EXPECT_EQ(std::string(out.lcd_line2), "0.0,0.0 d4.00   ");

  rlink::StatusFrame st;
  st.mode = rlink::Mode::kLine;
  st.observer = rlink::ObserverKind::kEkf;
  st.x_m = -12.34f;
  st.y_m = 5.0f;
  char l1[17], l2[17];
  app::format_lcd(st, 0x5, l1, l2);
  EXPECT_EQ(std::string(l2), "IR 101 -12.3,5.0");
  EXPECT_EQ(std::string(l1).substr(0, 8), "LIN EKF ");
}

TEST(MotorBoard, LcdIsRefreshedWhenEveryTickCarriesAFrame) {
  // Without idle ticks the refresh still comes, a period late at most.
  MotorBoard board;
  idle(&board, 0);
  Stream s;
  uint32_t t = 0;
  int updates = 0;
  for (int i = 0; i < 100; ++i) updates += send(&board, t += 20000, s.next()).lcd_fresh ? 1 : 0;
  EXPECT_GE(updates, 3);  // 2 s at 4 Hz would be 8; every other slot at worst
}

TEST(MotorBoard, SerialCommandReconfiguresAndRestarts) {
  Stream s;
  uint32_t t0 = 0;
  MotorBoard board = driving_board(&s, &t0);
  const char bad[] = "observer magic";
  EXPECT_EQ(board.command(bad, sizeof bad - 1), app::CommandResult::kBadArgument);
  EXPECT_EQ(board.config().observer, rlink::ObserverKind::kDeadReckoning);
  EXPECT_FALSE(board.failsafe());
  const char good[] = "observer ekf";
  EXPECT_EQ(board.command(good, sizeof good - 1), app::CommandResult::kOk);
  EXPECT_EQ(board.config().observer, rlink::ObserverKind::kEkf);
  EXPECT_TRUE(board.failsafe());  // a new run: waits for fresh frames
  EXPECT_TRUE(braked(board.outputs()));
  EXPECT_FALSE(board.started());
  send(&board, t0 + 20000, s.next());
  const MotorOutputs& out = send(&board, t0 + 40000, s.next());
  EXPECT_FALSE(out.failsafe);
  EXPECT_EQ(status_of(out).observer, rlink::ObserverKind::kEkf);
}

TEST(MotorBoard, LineModeDrivesStraightOnTheLine) {
  BoardConfig cfg;
  cfg.mode = rlink::Mode::kLine;
  MotorBoard board(cfg);
  Stream s;
  s.line_code = 0x2;  // (0,1,0)
  uint32_t t = 0;
  for (int i = 0; i < 10; ++i) send(&board, t += 20000, s.next());
  EXPECT_TRUE(driving_forward(board.outputs()));
  EXPECT_NEAR(board.outputs().left.pwm, board.outputs().right.pwm, 2);
  EXPECT_EQ(board.guidance_state(), static_cast<uint8_t>(rover::guidance::LineState::kStraight));
  const rlink::StatusFrame st = status_of(board.outputs());
  EXPECT_EQ(st.mode, rlink::Mode::kLine);
  EXPECT_STREQ(app::guidance_state_name(rlink::Mode::kLine, st.guidance_state), "straight");
}

TEST(MotorBoard, FlashGuidanceStateNamesEqualRamNames) {
  for (rlink::Mode m : {rlink::Mode::kTarget, rlink::Mode::kLine}) {
    for (int g = 0; g < 16; ++g) {
      const uint8_t u = static_cast<uint8_t>(g);
      EXPECT_STREQ(app::guidance_state_name_flash(m, u), app::guidance_state_name(m, u));
    }
  }
  EXPECT_STREQ(app::guidance_state_name(rlink::Mode::kTarget, 1), "escape");
}

TEST(MotorBoard, LineModeTurnsTowardsTheLine) {
  BoardConfig cfg;
  cfg.mode = rlink::Mode::kLine;
  MotorBoard board(cfg);
  Stream s;
  s.line_code = 0x2;
  uint32_t t = 0;
  for (int i = 0; i < 5; ++i) send(&board, t += 20000, s.next());
  s.line_code = 0x4;  // (1,0,0): the line drifted to the left
  for (int i = 0; i < 5; ++i) send(&board, t += 20000, s.next());
  EXPECT_EQ(board.guidance_state(), static_cast<uint8_t>(rover::guidance::LineState::kSlightLeft));
  EXPECT_GT(board.last_control().yaw_rate_cmd_rad_s, 0.5f);
  EXPECT_GT(board.outputs().right.pwm, board.outputs().left.pwm);
}

TEST(MotorBoard, LineLostRaisesAnEventAndStops) {
  BoardConfig cfg;
  cfg.mode = rlink::Mode::kLine;
  MotorBoard board(cfg);
  Stream s;
  s.line_code = 0x4;
  uint32_t t = 0;
  for (int i = 0; i < 5; ++i) send(&board, t += 20000, s.next());
  s.line_code = 0x0;  // gone, last seen on the left: search left, then lost after t_lost = 4 s
  int lost_events = 0;
  for (int i = 0; i < 250; ++i) lost_events += send(&board, t += 20000, s.next()).events.line_lost ? 1 : 0;
  EXPECT_EQ(lost_events, 1);
  EXPECT_EQ(board.guidance_state(), static_cast<uint8_t>(rover::guidance::LineState::kLost));
  EXPECT_TRUE(braked(board.outputs()));
  EXPECT_FALSE(board.failsafe());
}

// ---- closed loop: SensorBoard -> MotorBoard -> unicycle plant -> raw readings ------------------------

namespace {

struct LoopResult {
  bool reached{false};
  double time_s{0.0};
  double final_distance_m{0.0};
  double max_lateral_m{0.0};
  bool stopped{false};
};

LoopResult closed_loop(const BoardConfig& cfg, double target_x_m, double duration_s) {
  app::SensorBoard sensor(cfg);
  MotorBoard motor(cfg);
  harness::Plant plant;
  harness::Rig rig;
  app::SensorInputs sin;
  std::vector<uint8_t> status;
  int pending_sonar = -1;
  LoopResult r;
  const double dt = 0.001;
  const int steps = static_cast<int>(duration_s / dt);
  for (int i = 0; i < steps; ++i) {
    const double t = i * dt;
    const uint32_t now = static_cast<uint32_t>(std::lround((t + dt) * 1e6));
    rig.fill(plant, t, dt, &sin);
    if (i % 10 != 0) sin.compass_fresh = false;  // compass at 100 Hz
    if (pending_sonar >= 0) {
      // Open space: the echo times out. Reported on the tick after the firing, as a HAL would.
      sin.echo_us[pending_sonar] = 38000;
      sin.echo_fresh[pending_sonar] = true;
      pending_sonar = -1;
    }
    sin.status_bytes = status.empty() ? nullptr : status.data();
    sin.status_size = static_cast<uint8_t>(status.size());
    const app::SensorOutputs& so = sensor.tick(now, sin);
    if (so.fire_sonar) pending_sonar = static_cast<int>(so.sonar_to_fire);
    MotorInputs min;
    if (so.sensor_frame_fresh) min.add_frame(so.sensor_frame, so.sensor_frame_size);
    const MotorOutputs& mo = motor.tick(now, min);
    // The I2C master reads the status back right after sending its frame.
    if (so.sensor_frame_fresh) status.assign(mo.status_frame, mo.status_frame + mo.status_frame_size);
    if (mo.events.target_reached && !r.reached) {
      r.reached = true;
      r.time_s = t;
    }
    plant.step(mo.left, mo.right, dt);
    r.max_lateral_m = std::max(r.max_lateral_m, std::fabs(plant.y_m));
    if (r.reached && t > r.time_s + 1.0) break;
  }
  r.final_distance_m = std::hypot(plant.x_m - target_x_m, plant.y_m);
  r.stopped = std::fabs(plant.v_left_m_s) < 0.01 && std::fabs(plant.v_right_m_s) < 0.01;
  return r;
}

}  // namespace

TEST(MotorBoard, ClosedLoopReachesTarget2mAhead) {
  BoardConfig cfg;
  cfg.target_x_m = 2.0f;
  const LoopResult r = closed_loop(cfg, 2.0, 15.0);
  EXPECT_TRUE(r.reached);
  EXPECT_LT(r.time_s, 10.0);
  EXPECT_LT(r.final_distance_m, 0.40);  // stop radius d_min = 0.30 m plus braking
  EXPECT_LT(r.max_lateral_m, 0.10);
  EXPECT_TRUE(r.stopped);
}

TEST(MotorBoard, ClosedLoopReachesTargetWithEveryObserver) {
  for (rlink::ObserverKind o :
       {rlink::ObserverKind::kKalman, rlink::ObserverKind::kEkf, rlink::ObserverKind::kLocator}) {
    BoardConfig cfg;
    cfg.target_x_m = 2.0f;
    cfg.observer = o;
    const LoopResult r = closed_loop(cfg, 2.0, 15.0);
    EXPECT_TRUE(r.reached) << static_cast<int>(o);
    EXPECT_LT(r.final_distance_m, 0.40) << static_cast<int>(o);
  }
}

TEST(MotorBoard, EkfUpdatesAfterTheControlStepKeepTheirOrder) {
  // With the EKF the compass update and a GPS fix received after the control step are applied in
  // the following ticks. Whether those ticks come (a board looping at 1 kHz) or not (frames only),
  // the filter runs the same sequence: the control steps see the same poses and command the same.
  BoardConfig cfg;
  cfg.observer = rlink::ObserverKind::kEkf;
  cfg.environment = app::Environment::kOutdoor;
  MotorBoard looping(cfg), framed(cfg);
  rover::sensing::GeodeticConverter geo;
  geo.set_origin(rover::sensing::GeoPoint(cfg.origin_lat_e7, cfg.origin_lon_e7));
  Stream s;
  uint32_t t = 0;
  for (int k = 0; k < 150; ++k) {
    rlink::SensorFrame f = s.next(0.3, 0.32);
    f.compass_yaw_rad = f.yaw_rad + 0.05f * static_cast<float>(std::sin(0.3 * k));  // a noisy compass
    std::vector<std::vector<uint8_t>> frames{harness::encode(f)};
    if (k % 25 == 24) {
      rlink::GpsFrame g;
      g.seq = s.seq++;
      const rover::sensing::GeoPoint fix = geo.to_geodetic(rover::math::Vec2(0.006f * static_cast<float>(k) + 0.8f, -0.3f));
      g.lat_e7 = fix.lat_e7;
      g.lon_e7 = fix.lon_e7;
      g.quality = 1;
      g.satellites = 9;
      g.hdop = 0.9f;
      frames.push_back(harness::encode(g));  // same tick, after the sensor frame
    }
    t += 20000;
    const MotorOutputs& a = looping.tick(t, harness::frames_input(frames));
    const MotorOutputs& b = framed.tick(t, harness::frames_input(frames));
    ASSERT_EQ(a.control_ran, b.control_ran) << k;
    ASSERT_TRUE(a.control_ran || k < 2) << k;  // after the failsafe's resume frames
    const rlink::StatusFrame sa = status_of(a), sb = status_of(b);
    ASSERT_EQ(sa.x_m, sb.x_m) << k;
    ASSERT_EQ(sa.y_m, sb.y_m) << k;
    ASSERT_EQ(sa.yaw_rad, sb.yaw_rad) << k;
    ASSERT_EQ(a.left.pwm, b.left.pwm) << k;
    ASSERT_EQ(a.right.pwm, b.right.pwm) << k;
    for (uint32_t i = 1; i < 20; ++i) idle(&looping, t + 1000u * i);
  }
  EXPECT_EQ(looping.gps_fixes_used(), 6u);
  EXPECT_GE(framed.gps_fixes_used(), 5u);  // the last one waits for the next frame
  EXPECT_GT(looping.ekf().status().heading_accepted, 100u);
  EXPECT_GT(looping.pose().x_m, 1.0f);  // the fixes moved it
}
