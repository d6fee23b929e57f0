// SPDX-License-Identifier: MIT
#include "rover/app/sensor_board.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "app/board_harness.h"
#include "rover/link/frame_codec.h"
#include "rover/log/log_record.h"
#include "rover/sensing/sonar.h"

using rover::app::SensorBoard;
using rover::app::SensorInputs;
using rover::app::SensorOutputs;
namespace rlink = rover::link;
namespace sensing = rover::sensing;

namespace {

rlink::SensorFrame decode(const SensorOutputs& out) {
  rlink::SensorFrame f;
  EXPECT_EQ(rlink::decode_sensor_frame(out.sensor_frame, out.sensor_frame_size, &f), rlink::DecodeStatus::kOk);
  return f;
}

/// Drive the board with a plant moving at constant tread speeds and yaw rate for duration_s,
/// ticking every 1 ms; returns the frames sent.
std::vector<rlink::SensorFrame> run_constant(SensorBoard* board, harness::Plant* plant, double duration_s,
                                             SensorInputs* in, uint32_t t0_us = 0) {
  harness::Rig rig;
  std::vector<rlink::SensorFrame> frames;
  const double dt = 0.001;
  const int n = static_cast<int>(std::lround(duration_s / dt));
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    rig.fill(*plant, static_cast<double>(t0_us) * 1e-6 + t, dt, in);
    // Edge times are absolute from t0_us: the rig works in seconds from 0.
    const uint32_t now = t0_us + static_cast<uint32_t>(std::lround((t + dt) * 1e6));
    const double w = plant->yaw_rate_rad_s();
    plant->yaw_rad = std::remainder(plant->yaw_rad + w * dt, 2.0 * M_PI);
    const SensorOutputs& out = board->tick(now, *in);
    if (out.sensor_frame_fresh) frames.push_back(decode(out));
  }
  return frames;
}

}  // namespace

TEST(SensorBoard, SendsFramesAt50Hz) {
  SensorBoard board;
  SensorInputs in;
  std::vector<uint32_t> sent_us;
  for (uint32_t t = 0; t <= 1000000; t += 1000) {
    if (board.tick(t, in).sensor_frame_fresh) sent_us.push_back(t);
  }
  ASSERT_EQ(sent_us.size(), 51u);  // t = 0, 20 ms, ..., 1000 ms
  for (size_t i = 1; i < sent_us.size(); ++i) EXPECT_EQ(sent_us[i] - sent_us[i - 1], 20000u);
  EXPECT_EQ(board.frames_sent(), 51u);
}

TEST(SensorBoard, SlowTicksDoNotBurst) {
  SensorBoard board;
  SensorInputs in;
  int frames = 0;
  // A 7 ms loop: one frame per due time, never two in one tick, average period still 20 ms.
  for (uint32_t t = 0; t < 1400000; t += 7000) frames += board.tick(t, in).sensor_frame_fresh ? 1 : 0;
  EXPECT_GE(frames, 60);
  EXPECT_LE(frames, 71);
  // A stall of 200 ms gives one frame, not ten.
  EXPECT_TRUE(board.tick(1600000, in).sensor_frame_fresh);
  EXPECT_FALSE(board.tick(1601000, in).sensor_frame_fresh);
}

TEST(SensorBoard, FrameCarriesSpeedsYawRateAndHeading) {
  SensorBoard board;
  SensorInputs in;
  in.direction_left = 1;
  in.direction_right = 1;
  harness::Plant plant;
  plant.v_left_m_s = 0.40;
  plant.v_right_m_s = 0.60;
  plant.yaw_rad = 0.5;
  const double w = plant.yaw_rate_rad_s();  // 0.2 / (1.9 * 0.131) = 0.80 rad/s
  const auto frames = run_constant(&board, &plant, 2.0, &in);
  ASSERT_GE(frames.size(), 99u);
  const rlink::SensorFrame& f = frames.back();
  // The run ends at 2.000 s; the last frame was taken at t_ms.
  const double t_frame = f.t_ms * 1e-3;
  const double yaw_at_frame = plant.yaw_rad - w * (2.0 - t_frame);
  EXPECT_NEAR(f.v_left_m_s, 0.40f, 0.01f);
  EXPECT_NEAR(f.v_right_m_s, 0.60f, 0.01f);
  EXPECT_NEAR(f.yaw_rate_rad_s, static_cast<float>(w), 0.01f);
  EXPECT_TRUE(f.gyro_valid);
  EXPECT_TRUE(f.compass_valid);
  // The heading follows the true yaw (started from the compass, integrated with the gyro).
  EXPECT_NEAR(rover::math::angle_diff_rad(f.yaw_rad, static_cast<float>(yaw_at_frame)), 0.0f, 0.02f);
  EXPECT_NEAR(rover::math::angle_diff_rad(f.compass_yaw_rad, static_cast<float>(yaw_at_frame)), 0.0f, 0.01f);
  // Tick counters: ~2 s at 0.4 m/s = 0.8 m = ~150 edges.
  EXPECT_NEAR(f.ticks_left, 0.4 * t_frame / harness::edge_m(), 1.5);
  EXPECT_NEAR(f.ticks_right, 0.6 * t_frame / harness::edge_m(), 1.5);
  // Sequence numbers count up by one per frame, t_ms by 20.
  for (size_t i = 1; i < frames.size(); ++i) {
    EXPECT_EQ(static_cast<uint8_t>(frames[i].seq - frames[i - 1].seq), 1u);
    EXPECT_EQ(frames[i].t_ms - frames[i - 1].t_ms, 20u);
  }
}

TEST(SensorBoard, DirectionComesFromTheStatusFrame) {
  SensorBoard board;
  SensorInputs in;
  rlink::StatusFrame s;
  s.dir_left = rlink::MotorDirection::kBackward;
  s.dir_right = rlink::MotorDirection::kForward;
  const std::vector<uint8_t> bytes = harness::encode(s);
  in.status_bytes = bytes.data();
  in.status_size = static_cast<uint8_t>(bytes.size());
  const SensorOutputs& out = board.tick(0, in);
  EXPECT_TRUE(out.status_fresh);
  EXPECT_EQ(out.status_result, rlink::DecodeStatus::kOk);
  EXPECT_EQ(out.status.dir_left, rlink::MotorDirection::kBackward);
  harness::Plant plant;
  plant.v_left_m_s = 0.3;
  plant.v_right_m_s = 0.3;
  SensorInputs moving;
  const auto frames = run_constant(&board, &plant, 1.0, &moving, 1000);
  ASSERT_FALSE(frames.empty());
  EXPECT_NEAR(frames.back().v_left_m_s, -0.3f, 0.01f);
  EXPECT_NEAR(frames.back().v_right_m_s, 0.3f, 0.01f);
  EXPECT_LT(frames.back().ticks_left, -40);
  EXPECT_GT(frames.back().ticks_right, 40);
}

TEST(SensorBoard, CorruptedStatusFrameIsCountedAndIgnored) {
  SensorBoard board;
  SensorInputs in;
  rlink::StatusFrame s;
  s.dir_left = rlink::MotorDirection::kBackward;
  s.x_m = 1.5f;
  std::vector<uint8_t> bytes = harness::encode(s);
  bytes[6] ^= 0x10;
  in.status_bytes = bytes.data();
  in.status_size = static_cast<uint8_t>(bytes.size());
  const SensorOutputs& out = board.tick(0, in);
  EXPECT_FALSE(out.status_fresh);
  EXPECT_EQ(out.status_result, rlink::DecodeStatus::kBadCrc);
  EXPECT_EQ(out.status.x_m, 0.0f);
  EXPECT_EQ(out.status.dir_left, rlink::MotorDirection::kRelease);
  EXPECT_EQ(board.status_link().counters().bad_crc, 1u);
  in.status_size = 5;  // a cut-off transfer fails the CRC over what arrived
  EXPECT_FALSE(board.tick(1000, in).status_fresh);
  in.status_size = 2;  // shorter than header + CRC
  EXPECT_FALSE(board.tick(2000, in).status_fresh);
  EXPECT_EQ(board.status_link().counters().bad_length, 1u);
  EXPECT_EQ(board.status_link().counters().rejected(), 3u);
}

TEST(SensorBoard, SonarsFireOneAtATimeInTurn) {
  SensorBoard board;
  SensorInputs in;
  std::vector<std::pair<uint32_t, sensing::SonarId>> fired;
  for (uint32_t t = 0; t < 400000; t += 1000) {
    const SensorOutputs& out = board.tick(t, in);
    if (out.fire_sonar) fired.emplace_back(t, out.sonar_to_fire);
  }
  ASSERT_EQ(fired.size(), 10u);
  for (size_t i = 0; i < fired.size(); ++i) {
    EXPECT_EQ(fired[i].first, 40000u * i);
    EXPECT_EQ(static_cast<size_t>(fired[i].second), i % 3);
  }
}

TEST(SensorBoard, RangesAndStatusesReachTheFrame) {
  SensorBoard board;
  SensorInputs in;
  in.echo_us[0] = sensing::sonar_echo_us(1.25f);
  in.echo_us[1] = 40000;  // no target: the HC-SR04's long pulse
  in.echo_us[2] = sensing::sonar_echo_us(0.01f);
  for (bool& f : in.echo_fresh) f = true;
  const SensorOutputs& out = board.tick(0, in);
  ASSERT_TRUE(out.sensor_frame_fresh);
  const rlink::SensorFrame f = decode(out);
  EXPECT_NEAR(f.sonar_left_m, 1.25f, 0.002f);
  EXPECT_EQ(f.sonar_left_status, rlink::SonarStatus::kOk);
  EXPECT_EQ(f.sonar_middle_status, rlink::SonarStatus::kTimeout);
  EXPECT_EQ(f.sonar_right_status, rlink::SonarStatus::kTooClose);
  EXPECT_TRUE(board.sonar(sensing::SonarId::kLeft).valid());
}

TEST(SensorBoard, StaleSonarBecomesNoEcho) {
  SensorBoard board;
  SensorInputs in;
  in.echo_us[1] = sensing::sonar_echo_us(0.8f);
  in.echo_fresh[1] = true;
  board.tick(0, in);
  in.clear();
  rlink::SensorFrame last;
  for (uint32_t t = 1000; t <= 400000; t += 1000) {
    const SensorOutputs& out = board.tick(t, in);
    if (!out.sensor_frame_fresh) continue;
    last = decode(out);
    if (t <= 300000) {
      EXPECT_EQ(last.sonar_middle_status, rlink::SonarStatus::kOk) << t;
    }
  }
  EXPECT_EQ(last.sonar_middle_status, rlink::SonarStatus::kNoEcho);
  EXPECT_EQ(last.sonar_middle_m, 0.0f);
  // Never measured: kNoEcho from the start.
  EXPECT_EQ(last.sonar_left_status, rlink::SonarStatus::kNoEcho);
}

TEST(SensorBoard, LineCodeIsActiveLow) {
  SensorBoard board;
  SensorInputs in;
  in.ir_left_high = false;  // LOW = line seen
  in.ir_middle_high = false;
  in.ir_right_high = true;
  EXPECT_EQ(decode(board.tick(0, in)).line_code, 0x6u);
  in.ir_left_high = true;
  in.ir_middle_high = true;
  in.ir_right_high = false;
  EXPECT_EQ(decode(board.tick(20000, in)).line_code, 0x1u);
}

TEST(SensorBoard, FrozenGyroIsReportedInvalid) {
  SensorBoard board;
  SensorInputs in;
  in.gyro_fresh = true;
  in.gyro_z_raw = 123;  // the same value every sample: an MPU6050 that stopped converting
  rlink::SensorFrame f;
  for (uint32_t t = 0; t <= 1000000; t += 10000) {
    const SensorOutputs& out = board.tick(t, in);
    if (out.sensor_frame_fresh) f = decode(out);
  }
  EXPECT_FALSE(f.gyro_valid);
  // A gyro that stops answering is invalid after the timeout.
  SensorBoard quiet;
  SensorInputs g;
  g.gyro_fresh = true;
  g.gyro_z_raw = 5;
  EXPECT_TRUE(decode(quiet.tick(0, g)).gyro_valid);
  g.gyro_fresh = false;
  EXPECT_FALSE(decode(quiet.tick(200000, g)).gyro_valid);
}

TEST(SensorBoard, LogRowEvery50msParsesBack) {
  SensorBoard board;
  SensorInputs in;
  in.echo_us[0] = sensing::sonar_echo_us(2.0f);
  in.echo_fresh[0] = true;
  rlink::StatusFrame s;
  s.x_m = 1.23f;
  s.failsafe = true;
  s.mode = rlink::Mode::kLine;
  const std::vector<uint8_t> status = harness::encode(s);
  in.status_bytes = status.data();
  in.status_size = static_cast<uint8_t>(status.size());
  std::vector<uint32_t> at;
  rover::log::LogRecord rec;
  for (uint32_t t = 0; t < 1000000; t += 1000) {
    const SensorOutputs& out = board.tick(t, in);
    in.clear();
    if (!out.log_fresh) continue;
    at.push_back(t);
    ASSERT_EQ(out.log_size, std::strlen(out.log_line));
    ASSERT_EQ(out.log_line[out.log_size - 1], '\n');
    ASSERT_EQ(rover::log::parse_row(out.log_line, out.log_size, &rec, nullptr), rover::log::ParseStatus::kOk);
  }
  ASSERT_EQ(at.size(), 20u);
  for (size_t i = 1; i < at.size(); ++i) EXPECT_EQ(at[i] - at[i - 1], 50000u);
  EXPECT_EQ(rec.t_ms, 950u);
  EXPECT_NEAR(rec.est_x_m, 1.23f, 0.01f);
  EXPECT_TRUE(rec.failsafe);
  EXPECT_EQ(rec.mode, 1u);
  EXPECT_EQ(rec.gps_age_ms, 0xFFFFFFFFu);  // no fix yet
  EXPECT_EQ(board.log_rows(), 20u);
}

TEST(SensorBoard, OneGpsFramePerFixEpoch) {
  SensorBoard board;
  SensorInputs in;
  const std::string epoch1 =
      harness::nmea("GPGGA,123519.00,5022.66794,N,00407.60938,W,1,08,0.9,45.0,M,50.0,M,,") +
      harness::nmea("GPRMC,123519.00,A,5022.66794,N,00407.60938,W,0.10,0.0,230394,,,A");
  const std::string epoch2 = harness::nmea("GPGGA,123520.00,5022.66800,N,00407.60900,W,1,08,1.2,45.0,M,50.0,M,,");
  int frames = 0;
  rlink::GpsFrame g;
  auto feed = [&](uint32_t t, const std::string& bytes) {
    in.clear();
    in.gps_bytes = reinterpret_cast<const uint8_t*>(bytes.data());
    in.gps_size = static_cast<uint16_t>(bytes.size());
    const SensorOutputs& out = board.tick(t, in);
    if (out.gps_frame_fresh) {
      ++frames;
      EXPECT_EQ(rlink::decode_gps_frame(out.gps_frame, out.gps_frame_size, &g), rlink::DecodeStatus::kOk);
    }
  };
  // The RMC of the same epoch arriving in a later tick must not repeat the fix.
  feed(0, epoch1.substr(0, epoch1.size() / 2));
  feed(1000, epoch1.substr(epoch1.size() / 2));
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(g.lat_e7, 503777990);  // 50 deg 22.66794' N
  EXPECT_EQ(g.lon_e7, -41268230);
  EXPECT_EQ(g.quality, 1u);
  EXPECT_EQ(g.satellites, 8u);
  EXPECT_NEAR(g.hdop, 0.9f, 0.051f);
  feed(1000000, epoch2);
  EXPECT_EQ(frames, 2);
  EXPECT_NEAR(g.hdop, 1.2f, 0.051f);
  // Frames share one sequence counter: the GPS frame takes a number between sensor frames.
  EXPECT_EQ(board.gps().counters().accepted, 3u);
}

TEST(SensorBoard, ClockIsContinuousAcrossMicrosWrap) {
  SensorBoard board;
  SensorInputs in;
  const uint32_t start = 0xFFFFFFFFu - 100000u;  // 100 ms before micros() wraps
  std::vector<rlink::SensorFrame> frames;
  for (uint32_t i = 0; i <= 300; ++i) {
    const SensorOutputs& out = board.tick(start + i * 1000u, in);
    if (out.sensor_frame_fresh) frames.push_back(decode(out));
  }
  ASSERT_EQ(frames.size(), 16u);
  for (size_t i = 1; i < frames.size(); ++i) EXPECT_EQ(frames[i].t_ms - frames[i - 1].t_ms, 20u);
}

TEST(SensorBoard, InputsRefuseTooManyEdges) {
  SensorInputs in;
  for (uint8_t i = 0; i < SensorInputs::kMaxEdges; ++i) EXPECT_TRUE(in.add_edge_left(i));
  EXPECT_FALSE(in.add_edge_left(99));
  EXPECT_EQ(in.edges_left_count, SensorInputs::kMaxEdges);
  in.clear();
  EXPECT_EQ(in.edges_left_count, 0u);
}

TEST(SensorBoard, SeedSpeedVariantCountsOver500ms) {
  rover::app::BoardConfig cfg;
  cfg.speed = rover::app::Variant::kSeed;
  SensorBoard board(cfg);
  EXPECT_EQ(board.encoder_left().params().variant, sensing::EncoderSpeedVariant::kSeed);
  SensorInputs in;
  in.direction_left = in.direction_right = 1;
  harness::Plant plant;
  plant.v_left_m_s = plant.v_right_m_s = 0.5;
  const auto frames = run_constant(&board, &plant, 1.2, &in);
  // Held over each 500 ms window: many identical consecutive values, close to 0.5 m/s.
  EXPECT_NEAR(frames.back().v_left_m_s, 0.5f, 0.02f);
  int same = 0;
  for (size_t i = 1; i < frames.size(); ++i) same += frames[i].v_left_m_s == frames[i - 1].v_left_m_s ? 1 : 0;
  EXPECT_GT(same, 40);
  board.configure(rover::app::BoardConfig());
  EXPECT_EQ(board.encoder_left().params().variant, sensing::EncoderSpeedVariant::kPeriod);
  EXPECT_EQ(board.params().frame_period_us, 20000u);
}

TEST(SensorBoard, CompassSampleBetweenGyroSamplesIsFused) {
  // Gyro at 100 Hz and compass at 15 Hz rarely land in the same 1 ms tick: a compass sample must
  // wait for the next fusion step instead of being dropped.
  SensorBoard board;
  SensorInputs in;
  for (uint32_t t_ms = 1; t_ms <= 3000; ++t_ms) {
    in.clear();
    if (t_ms % 10 == 0) {
      in.gyro_z_raw = harness::gyro_raw(0.0, t_ms / 10);
      in.gyro_fresh = true;
    }
    if (t_ms % 66 == 3) {
      harness::compass_raw(1.0, &in.mag_x_raw, &in.mag_y_raw, &in.mag_z_raw);
      in.compass_fresh = true;
    }
    board.tick(t_ms * 1000u, in);
  }
  // 45 compass samples in 3 s; all but the first (which initialises) are fused.
  EXPECT_GE(board.heading().status().compass_accepted, 40u);
  EXPECT_NEAR(rover::math::angle_diff_rad(board.heading().yaw_rad(), 1.0f), 0.0f, 0.02f);
}

// ------------------------------------------------------------------ gyro bias at start-up

namespace {

constexpr double kBias = 0.03;  // MPU6050 zero-rate offset of the synthetic gyro [rad/s]

/// A robot standing still at `yaw` with a biased gyro (100 Hz) and, if `compass`, a valid compass at
/// 15 Hz; ticks every 1 ms from t_ms = first_ms to last_ms inclusive. `each(t_ms, &in)` may add
/// edges or a status frame before the tick. Returns the largest |heading - yaw| after check_from_ms.
template <typename Each>
double stand(SensorBoard* board, double yaw, bool compass, uint32_t first_ms, uint32_t last_ms,
             uint32_t check_from_ms, Each each) {
  SensorInputs in;
  double worst = 0.0;
  for (uint32_t t_ms = first_ms; t_ms <= last_ms; ++t_ms) {
    in.clear();
    if (t_ms % 10 == 0) {
      in.gyro_z_raw = harness::gyro_raw(kBias, t_ms / 10);
      in.gyro_fresh = true;
    }
    const uint32_t phase = t_ms % 200;  // 15 Hz: three samples every 200 ms
    if (compass && (phase == 3 || phase == 70 || phase == 136)) {
      harness::compass_raw(yaw, &in.mag_x_raw, &in.mag_y_raw, &in.mag_z_raw);
      in.compass_fresh = true;
    }
    each(t_ms, &in);
    board->tick(t_ms * 1000u, in);
    if (t_ms >= check_from_ms) {
      const double e = std::fabs(static_cast<double>(
          rover::math::angle_diff_rad(board->heading().yaw_rad(), static_cast<float>(yaw))));
      worst = std::fmax(worst, e);
    }
  }
  return worst;
}

double deg(double rad) { return rad * 180.0 / M_PI; }

}  // namespace

TEST(SensorBoard, GyroBiasIsCalibratedAtRestAtBoot) {
  // No compass (indoors, or not fitted): only the calibration can stop the heading drifting.
  SensorBoard board;
  EXPECT_EQ(board.gyro_calibration(), rover::app::GyroCalibration::kRunning);
  stand(&board, 0.0, false, 1, 3000, 0, [](uint32_t, SensorInputs*) {});
  ASSERT_EQ(board.gyro_calibration(), rover::app::GyroCalibration::kDone);
  // 200 samples at 100 Hz: done after 2 s; the dither of the synthetic gyro averages to +0.5 LSB.
  const double lsb = static_cast<double>(sensing::gyro_rad_s_per_lsb(sensing::GyroRange::k250Dps));
  EXPECT_NEAR(board.gyro().bias_rad_s(), kBias + 0.5 * lsb, 1.0 * lsb);
  EXPECT_FLOAT_EQ(board.heading().bias_rad_s(), 0.0f);  // the fusion sees a calibrated gyro
  const float yaw_done = board.heading().yaw_rad();
  EXPECT_LT(std::fabs(yaw_done), 0.07f);  // what drifted during the 2 s calibration (0.03 rad/s)
  // From here on the heading holds: 10 s more at rest move it by less than 0.01 rad (0.3 rad before).
  stand(&board, 0.0, false, 3001, 13000, 0, [](uint32_t, SensorInputs*) {});
  EXPECT_NEAR(rover::math::angle_diff_rad(board.heading().yaw_rad(), yaw_done), 0.0f, 0.01f);
  SensorInputs in;
  in.gyro_z_raw = harness::gyro_raw(kBias, 7);
  in.gyro_fresh = true;
  EXPECT_NEAR(decode(board.tick(13020000u, in)).yaw_rate_rad_s, 0.0f, 0.002f);
}

TEST(SensorBoard, MovingBeforeCalibrationFallsBackToTheOnlineBias) {
  // The wheels turn 0.5 s after boot: the calibration is abandoned (the gyro bias stays as
  // configured) and the fusion learns the bias from the compass while the robot drives straight.
  SensorBoard board;
  harness::Plant plant;
  harness::Rig rig;
  plant.yaw_rad = 0.7;
  SensorInputs in;
  double worst_late = 0.0;
  for (uint32_t t_ms = 1; t_ms <= 60000; ++t_ms) {
    const double t = t_ms * 1e-3;
    if (t_ms == 500) plant.v_left_m_s = plant.v_right_m_s = 0.3;
    rig.fill(plant, t - 1e-3, 1e-3, &in);
    in.direction_left = in.direction_right = t_ms >= 500 ? 1 : 0;
    in.gyro_fresh = t_ms % 10 == 0;
    in.gyro_z_raw = harness::gyro_raw(plant.yaw_rate_rad_s() + kBias, t_ms / 10);
    const uint32_t phase = t_ms % 200;
    in.compass_fresh = phase == 3 || phase == 70 || phase == 136;
    board.tick(t_ms * 1000u, in);
    if (t_ms < 500) {
      EXPECT_EQ(board.gyro_calibration(), rover::app::GyroCalibration::kRunning) << t_ms;
    }
    if (t_ms > 30000) {
      worst_late = std::fmax(worst_late, std::fabs(static_cast<double>(rover::math::angle_diff_rad(
                                             board.heading().yaw_rad(), static_cast<float>(plant.yaw_rad)))));
    }
  }
  EXPECT_EQ(board.gyro_calibration(), rover::app::GyroCalibration::kAbandoned);
  EXPECT_FLOAT_EQ(board.gyro().bias_rad_s(), 0.0f);
  EXPECT_NEAR(board.heading().bias_rad_s(), kBias, 0.003);
  EXPECT_LT(deg(worst_late), 1.0);
  EXPECT_TRUE(board.heading().initialised());
}

TEST(SensorBoard, GyroCalibrationNeedsTheMotorsStopped) {
  // A status frame commanding a direction means the motor board drives: not at rest, even before
  // the first encoder edge (a stalled or slipping start). Braked / released motors are at rest.
  for (const rlink::MotorDirection d : {rlink::MotorDirection::kForward, rlink::MotorDirection::kBackward,
                                        rlink::MotorDirection::kBrake, rlink::MotorDirection::kRelease}) {
    SensorBoard board;
    rlink::StatusFrame s;
    s.dir_left = d;
    s.dir_right = rlink::MotorDirection::kBrake;
    const std::vector<uint8_t> bytes = harness::encode(s);
    stand(&board, 0.0, true, 1, 2500, 0, [&](uint32_t t_ms, SensorInputs* in) {
      if (t_ms == 300) {
        in->status_bytes = bytes.data();
        in->status_size = static_cast<uint8_t>(bytes.size());
      }
    });
    const bool drives = d == rlink::MotorDirection::kForward || d == rlink::MotorDirection::kBackward;
    EXPECT_EQ(board.gyro_calibration(),
              drives ? rover::app::GyroCalibration::kAbandoned : rover::app::GyroCalibration::kDone)
        << static_cast<int>(d);
  }
  // One encoder edge is enough to call the robot moving.
  SensorBoard pushed;
  stand(&pushed, 0.0, true, 1, 2500, 0, [](uint32_t t_ms, SensorInputs* in) {
    if (t_ms == 1200) in->add_edge_left(t_ms * 1000u);
  });
  EXPECT_EQ(pushed.gyro_calibration(), rover::app::GyroCalibration::kAbandoned);
  EXPECT_FLOAT_EQ(pushed.gyro().bias_rad_s(), 0.0f);
}

TEST(SensorBoard, GyroCalibrationIsOffForTheSeedHeadingAndWhenDisabled) {
  rover::app::BoardConfig seed;
  seed.heading = rover::app::Variant::kSeed;
  SensorBoard board(seed);
  stand(&board, 0.0, false, 1, 3000, 0, [](uint32_t, SensorInputs*) {});
  EXPECT_EQ(board.gyro_calibration(), rover::app::GyroCalibration::kOff);
  EXPECT_FLOAT_EQ(board.gyro().bias_rad_s(), 0.0f);
  rover::app::SensorBoardParams p;
  p.gyro_calibration.samples = 0;
  SensorBoard off(rover::app::BoardConfig(), p);
  EXPECT_EQ(off.gyro_calibration(), rover::app::GyroCalibration::kOff);
  EXPECT_EQ(off.params().gyro_calibration.samples, 0u);
}

TEST(SensorBoard, FrozenGyroIsNotTakenForItsBias) {
  SensorBoard board;
  SensorInputs in;
  in.gyro_fresh = true;
  in.gyro_z_raw = 400;  // stuck: 400 LSB = 0.053 rad/s, repeated
  for (uint32_t t = 10000; t <= 5000000; t += 10000) board.tick(t, in);
  EXPECT_EQ(board.gyro_calibration(), rover::app::GyroCalibration::kRunning);
  EXPECT_FLOAT_EQ(board.gyro().bias_rad_s(), 0.0f);
}

TEST(SensorBoard, HeadingHoldsTheCompassAtRestWithABiasedGyro) {
  // Reported on an earlier build: standing still with the compass valid, the fused heading ran
  // through 360 deg at the gyro bias rate (the compass samples were dropped and their gains cut by
  // the gyro/compass rate ratio). 0.03 rad/s of bias, compass at 15 Hz, 60 s: it stays within a few
  // degrees of the compass, with the boot calibration and without it (fusion's online bias only).
  for (const uint16_t samples : {static_cast<uint16_t>(200), static_cast<uint16_t>(0)}) {
    rover::app::SensorBoardParams p;
    p.gyro_calibration.samples = samples;
    SensorBoard board(rover::app::BoardConfig(), p);
    const double worst = stand(&board, 1.0, true, 1, 60000, 10, [](uint32_t, SensorInputs*) {});
    EXPECT_LT(deg(worst), samples > 0 ? 3.0 : 5.0) << samples;
    const float final_rad = rover::math::angle_diff_rad(board.heading().yaw_rad(), 1.0f);
    EXPECT_NEAR(final_rad, 0.0f, rover::math::deg_to_rad(0.5f)) << samples;
    EXPECT_GT(board.heading().status().compass_accepted, 850u) << samples;  // ~900 in 60 s, all used
  }
}
