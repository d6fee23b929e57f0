// SPDX-License-Identifier: MIT
#pragma once
// The sensor board's logic (ARCHITECTURE.md "The boards"): one pure step
//   const SensorOutputs& out = board.tick(now_us, inputs)
// from raw readings (encoder edge times, gyro/compass LSB, sonar echo us, IR pin levels, NMEA bytes,
// the status frame read back from the motor board) to what the HAL sends and writes: a sensor frame
// every frame_period_us (the 50 Hz control rate), a GPS frame per new fix, a log row every
// log_period_us, which sonar to fire next (one at a time, in turn), and the decoded status.
// The board converts to SI with rover::sensing, fuses the heading (rover::estimation::HeadingFusion),
// encodes with rover::link and formats with rover::log. It reads no clock and no pin.
// At boot, while the robot stands still (no encoder edge, neither motor driven), it averages the gyro
// for its zero-rate offset (rover::sensing::GyroBiasCalibrator) and subtracts it from then on; if the
// robot moves first, the heading fusion's online bias estimate (compass-driven) does that job alone.
#include <stddef.h>
#include <stdint.h>

#include "rover/app/board_clock.h"
#include "rover/app/board_config.h"
#include "rover/estimation/heading_fusion.h"
#include "rover/link/frame_codec.h"
#include "rover/link/frames.h"
#include "rover/link/link_monitor.h"
#include "rover/log/log_record.h"
#include "rover/sensing/compass.h"
#include "rover/sensing/encoder_speed.h"
#include "rover/sensing/gyro.h"
#include "rover/sensing/line_sensors.h"
#include "rover/sensing/nmea_parser.h"
#include "rover/sensing/sonar.h"

namespace rover {
namespace app {

/// State of the boot-time gyro bias calibration.
enum class GyroCalibration : uint8_t {
  kRunning = 0,    ///< at rest since boot: averaging gyro samples
  kDone = 1,       ///< offset measured; subtracted from the gyro while the heading variant is kDefault
  kAbandoned = 2,  ///< the robot moved first: the fusion's online bias estimate is all there is
  kOff = 3,        ///< disabled (gyro_calibration.samples = 0) or the seed heading variant (no calibration)
};

/// Robot constants and timing of the sensor board (module parameters included, for construction).
struct SensorBoardParams {
  /// Both wheels' encoders; the variant is taken from BoardConfig::speed.
  sensing::EncoderSpeedParams encoder{};
  /// Gyro scale and orientation; bias_rad_s is the configured offset, replaced by the boot calibration.
  sensing::GyroParams gyro{};
  /// Boot-time at-rest calibration of the gyro offset (200 samples = 2 s of the 100 Hz MPU6050);
  /// samples = 0 disables it. Only with the kDefault heading: the seed never calibrated.
  sensing::GyroBiasCalibratorParams gyro_calibration{};
  sensing::CompassParams compass{};
  sensing::SonarParams sonar{};
  sensing::LineSensorsParams line{};
  sensing::NmeaParserParams nmea{};
  /// Sensor frame period, the motor board's control period (50 Hz) [us].
  uint32_t frame_period_us{20000};
  /// Log row period [us] (log::kLogPeriodMs).
  uint32_t log_period_us{log::kLogPeriodMs * 1000u};
  /// Time between two sonar firings, one sonar at a time in turn. An HC-SR04 without a target
  /// holds its echo ~38 ms; firing the next one sooner can catch that ping's late reflections [us].
  uint32_t sonar_period_us{40000};
  /// A sonar reading older than this is reported as kNoEcho (its sonar stopped answering) [us].
  uint32_t sonar_stale_us{300000};
  /// The gyro is reported invalid when no sample came for this long [us].
  uint32_t gyro_timeout_us{100000};
  /// The compass is reported invalid when no sample came for this long [us].
  uint32_t compass_timeout_us{500000};
  /// Kinematic slip parameter alpha and track B for the encoder yaw rate, (v_r - v_l)/(alpha B),
  /// used by the heading fusion while the gyro is invalid [-], [m].
  float alpha{1.9f};
  float track_m{0.131f};
};

/// Raw readings since the previous tick. Fill, tick, clear().
struct SensorInputs {
  /// Edge timestamps one tick can carry per wheel; the HAL leaves the rest queued for the next tick.
  static constexpr uint8_t kMaxEdges = 16;

  /// New encoder edge timestamps, oldest first [us] (micros()).
  uint32_t edges_left_us[kMaxEdges]{};
  uint8_t edges_left_count{0};
  uint32_t edges_right_us[kMaxEdges]{};
  uint8_t edges_right_count{0};
  /// Commanded rolling direction override per side (+1 forward, -1 reverse); 0 = take it from the
  /// last valid status frame (the normal case: the encoders cannot see direction).
  int8_t direction_left{0};
  int8_t direction_right{0};
  /// MPU6050 gyro z [LSB]; gyro_fresh = a new sample was read this tick (the device answered).
  int16_t gyro_z_raw{0};
  bool gyro_fresh{false};
  /// Magnetometer x, y, z in the sensor's axes [LSB]; compass_fresh = a new sample this tick.
  int16_t mag_x_raw{0};
  int16_t mag_y_raw{0};
  int16_t mag_z_raw{0};
  bool compass_fresh{false};
  /// Echo pulse width per sonar (index sensing::SonarId) [us]; echo_fresh = this sonar completed
  /// (or timed out) a measurement since the last tick. 0 us = no pulse seen.
  uint32_t echo_us[sensing::kSonarCount]{};
  bool echo_fresh[sensing::kSonarCount]{};
  /// IR pin levels, true = HIGH (the modules are active-low: LOW = line seen).
  bool ir_left_high{true};
  bool ir_middle_high{true};
  bool ir_right_high{true};
  /// GPS UART bytes received since the last tick (null when gps_size == 0).
  const uint8_t* gps_bytes{nullptr};
  uint16_t gps_size{0};
  /// The status frame read back from the motor board this tick (null / 0 when none was read).
  const uint8_t* status_bytes{nullptr};
  uint8_t status_size{0};

  /// Append an edge; false (edge not stored) when kMaxEdges are already queued.
  bool add_edge_left(uint32_t t_us);
  bool add_edge_right(uint32_t t_us);
  /// Back to "nothing new" (keeps the IR levels and the direction overrides).
  void clear();
};

/// What the HAL does after the tick. Fresh flags are true only in the tick that produced the item.
struct SensorOutputs {
  /// Encoded sensor frame (link::encode_sensor_frame), to send to the motor board.
  uint8_t sensor_frame[link::kSensorFrameSize]{};
  uint8_t sensor_frame_size{0};
  bool sensor_frame_fresh{false};
  /// Encoded GPS frame, once per new fix.
  uint8_t gps_frame[link::kGpsFrameSize]{};
  uint8_t gps_frame_size{0};
  bool gps_frame_fresh{false};
  /// One CSV row (log::format_row) ending in "\n", NUL-terminated, for the SD card and the serial port.
  char log_line[log::kMaxRowChars + 1]{};
  uint16_t log_size{0};
  bool log_fresh{false};
  /// Fire this sonar now (one at a time, in turn).
  bool fire_sonar{false};
  sensing::SonarId sonar_to_fire{sensing::SonarId::kLeft};
  /// Last valid status frame from the motor board (pose, commands, mode; for the LCD and the log).
  link::StatusFrame status{};
  /// A status frame was read this tick and passed its checks.
  bool status_fresh{false};
  /// Outcome of decoding this tick's status bytes (kOk also when none were given).
  link::DecodeStatus status_result{link::DecodeStatus::kOk};
};

/// RAM budget of one SensorBoard on the ATmega2560 (which also holds the SD card's 512-byte block
/// buffer): sensor_board.cpp static_asserts it when compiled by avr-g++. Measured (avr-g++ 5.4 -Os):
/// 1424 bytes, of which SensorOutputs 373 (the 273-byte log row), NmeaParser 358, encoders 2 x 122, the
/// boot gyro calibration 38 [bytes].
constexpr size_t kSensorBoardRamBudget = 1536;

/// The sensor board: SI conversion, heading fusion, frames, log, sonar schedule.
class SensorBoard {
 public:
  explicit SensorBoard(const BoardConfig& config = BoardConfig(),
                       const SensorBoardParams& params = SensorBoardParams());

  /// One step at now_us [us] (micros(), wraps at 2^32) with the readings since the last step.
  const SensorOutputs& tick(uint32_t now_us, const SensorInputs& inputs);

  /// Apply a new configuration (speed and heading variants); modules whose variant changed restart.
  void configure(const BoardConfig& config);
  const BoardConfig& config() const { return _config; }
  /// The parameters the board runs with (rebuilt from its modules).
  SensorBoardParams params() const;
  /// Outputs of the last tick.
  const SensorOutputs& outputs() const { return _out; }

  /// Board clock: milliseconds since the first tick's now_us / 1000, continuous across the
  /// 71-minute wrap of micros() [ms].
  uint32_t clock_ms() const { return _clock.ms(); }
  const sensing::EncoderSpeed& encoder_left() const { return _enc_left; }
  const sensing::EncoderSpeed& encoder_right() const { return _enc_right; }
  const sensing::Gyro& gyro() const { return _gyro; }
  /// Boot-time gyro bias calibration: its state and the calibrator (count, restarts, bias).
  GyroCalibration gyro_calibration() const { return _gyro_cal_state; }
  const sensing::GyroBiasCalibrator& gyro_calibrator() const { return _gyro_cal; }
  const sensing::Compass& compass() const { return _compass; }
  const estimation::HeadingFusion& heading() const { return _fusion; }
  const sensing::LineSensors& line() const { return _line; }
  const sensing::NmeaParser& gps() const { return _nmea; }
  /// Last converted echo of sonar `id` (kNoEcho until the first, or when stale at the last frame).
  sensing::SonarReading sonar(sensing::SonarId id) const;
  /// Health of the status frames read back from the motor board.
  const link::LinkMonitor& status_link() const { return _status_link; }
  /// Frames (sensor and GPS) sent so far.
  uint32_t frames_sent() const { return _frames_sent; }
  /// Log rows produced so far.
  uint32_t log_rows() const { return _log_rows; }

 private:
  void read_status(const SensorInputs& in);
  void read_heading(uint32_t now_us, const SensorInputs& in);
  void calibrate_gyro(int16_t raw_z);
  void apply_gyro_bias();
  void read_sonars(uint32_t now_us, const SensorInputs& in);
  void schedule_sonar(uint32_t now_us);
  void read_gps(uint32_t now_us, const SensorInputs& in);
  void fill_frame(uint32_t now_us, link::SensorFrame* frame) const;
  void send_frame(uint32_t now_us);
  void write_log(uint32_t now_us);
  bool gyro_ok(uint32_t now_us) const;
  bool compass_ok(uint32_t now_us) const;

  BoardConfig _config;
  // Board-level parameters (the module parameters live in the modules).
  uint32_t _frame_period_us;
  uint32_t _log_period_us;
  uint32_t _sonar_period_us;
  uint32_t _sonar_stale_us;
  uint32_t _gyro_timeout_us;
  uint32_t _compass_timeout_us;
  float _alpha;
  float _track_m;
  sensing::SonarParams _sonar_params;
  float _gyro_bias_rad_s;  // configured offset (params.gyro.bias_rad_s), used until calibrated
  sensing::GyroBiasCalibratorParams _gyro_cal_params;

  sensing::EncoderSpeed _enc_left;
  sensing::EncoderSpeed _enc_right;
  sensing::Gyro _gyro;
  sensing::GyroBiasCalibrator _gyro_cal;
  GyroCalibration _gyro_cal_state;
  sensing::Compass _compass;
  estimation::HeadingFusion _fusion;
  sensing::LineSensors _line;
  sensing::NmeaParser _nmea;
  link::LinkMonitor _status_link;

  SensorOutputs _out;

  MsClock _clock;
  bool _started{false};
  uint32_t _next_frame_us{0};
  uint32_t _next_log_us{0};
  uint32_t _next_sonar_us{0};
  uint8_t _next_sonar{0};
  uint8_t _seq{0};
  uint32_t _frames_sent{0};
  uint32_t _log_rows{0};

  bool _have_gyro{false};
  uint32_t _gyro_us{0};
  bool _have_compass{false};
  bool _compass_pending{false};  // a fresh compass sample not yet given to the fusion
  uint32_t _compass_us{0};
  bool _have_fusion{false};
  uint32_t _fusion_us{0};

  float _sonar_range_m[sensing::kSonarCount]{};
  sensing::SonarStatus _sonar_status[sensing::kSonarCount]{};
  uint32_t _sonar_us[sensing::kSonarCount]{};
  bool _sonar_seen[sensing::kSonarCount]{};

  // Last GPS fix sent: position_updates count, time of day (ms), position.
  uint32_t _gps_updates{0};
  bool _have_fix{false};
  uint32_t _fix_clock_ms{0};
  uint32_t _fix_time_ms{0xFFFFFFFFu};
  sensing::GeoPoint _fix_position{};
};

}  // namespace app
}  // namespace rover
