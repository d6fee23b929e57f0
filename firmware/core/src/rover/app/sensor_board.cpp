// SPDX-License-Identifier: MIT
#include "rover/app/sensor_board.h"

#include <math.h>

#include "rover/estimation/dead_reckoning.h"

namespace rover {
namespace app {

#if defined(__AVR__)
static_assert(sizeof(SensorBoard) <= kSensorBoardRamBudget, "SensorBoard outgrew its AVR RAM budget");
#endif

namespace {

sensing::EncoderSpeedParams with_variant(sensing::EncoderSpeedParams p, Variant v) {
  p.variant = v == Variant::kSeed ? sensing::EncoderSpeedVariant::kSeed : sensing::EncoderSpeedVariant::kPeriod;
  return p;
}

estimation::HeadingFusionParams fusion_params(Variant v) {
  return v == Variant::kSeed ? estimation::HeadingFusion::seed_params() : estimation::HeadingFusion::default_params();
}

int8_t status_direction(link::MotorDirection d) {
  if (d == link::MotorDirection::kForward) return 1;
  if (d == link::MotorDirection::kBackward) return -1;
  return 0;  // released or braked: the wheel keeps (or coasts in) its last direction
}

link::SonarStatus to_link(sensing::SonarStatus s) {
  // Same values by construction (frames.h), checked here so a change on either side is caught.
  static_assert(static_cast<uint8_t>(sensing::SonarStatus::kTimeout) ==
                    static_cast<uint8_t>(link::SonarStatus::kTimeout),
                "sonar status values agree");
  return static_cast<link::SonarStatus>(static_cast<uint8_t>(s));
}

uint32_t time_of_day_ms(const sensing::NmeaTime& t) {
  return ((static_cast<uint32_t>(t.hour) * 60u + t.minute) * 60u + t.second) * 1000u + t.millisecond;
}

}  // namespace

bool SensorInputs::add_edge_left(uint32_t t_us) {
  if (edges_left_count >= kMaxEdges) return false;
  edges_left_us[edges_left_count++] = t_us;
  return true;
}

bool SensorInputs::add_edge_right(uint32_t t_us) {
  if (edges_right_count >= kMaxEdges) return false;
  edges_right_us[edges_right_count++] = t_us;
  return true;
}

void SensorInputs::clear() {
  edges_left_count = 0;
  edges_right_count = 0;
  gyro_fresh = false;
  compass_fresh = false;
  for (uint8_t i = 0; i < sensing::kSonarCount; ++i) echo_fresh[i] = false;
  gps_bytes = nullptr;
  gps_size = 0;
  status_bytes = nullptr;
  status_size = 0;
}

SensorBoard::SensorBoard(const BoardConfig& config, const SensorBoardParams& params)
    : _config(config),
      _frame_period_us(params.frame_period_us > 0 ? params.frame_period_us : 20000u),
      _log_period_us(params.log_period_us > 0 ? params.log_period_us : log::kLogPeriodMs * 1000u),
      _sonar_period_us(params.sonar_period_us > 0 ? params.sonar_period_us : 40000u),
      _sonar_stale_us(params.sonar_stale_us),
      _gyro_timeout_us(params.gyro_timeout_us),
      _compass_timeout_us(params.compass_timeout_us),
      _alpha(params.alpha),
      _track_m(params.track_m),
      _sonar_params(params.sonar),
      _gyro_bias_rad_s(params.gyro.bias_rad_s),
      _gyro_cal_params(params.gyro_calibration),
      _enc_left(with_variant(params.encoder, config.speed)),
      _enc_right(with_variant(params.encoder, config.speed)),
      _gyro(params.gyro),
      _gyro_cal(params.gyro, params.gyro_calibration),
      _gyro_cal_state(params.gyro_calibration.samples > 0 && config.heading == Variant::kDefault
                          ? GyroCalibration::kRunning
                          : GyroCalibration::kOff),
      _compass(params.compass),
      _fusion(fusion_params(config.heading)),
      _line(params.line),
      _nmea(params.nmea) {}

SensorBoardParams SensorBoard::params() const {
  SensorBoardParams p;
  p.encoder = _enc_left.params();
  p.gyro = _gyro.params();
  p.gyro.bias_rad_s = _gyro_bias_rad_s;  // the configured offset; a new board calibrates for itself
  p.gyro_calibration = _gyro_cal_params;
  p.compass = _compass.params();
  p.sonar = _sonar_params;
  p.line = _line.params();
  p.nmea = _nmea.params();
  p.frame_period_us = _frame_period_us;
  p.log_period_us = _log_period_us;
  p.sonar_period_us = _sonar_period_us;
  p.sonar_stale_us = _sonar_stale_us;
  p.gyro_timeout_us = _gyro_timeout_us;
  p.compass_timeout_us = _compass_timeout_us;
  p.alpha = _alpha;
  p.track_m = _track_m;
  return p;
}

void SensorBoard::configure(const BoardConfig& config) {
  if (config.speed != _config.speed) {
    // A new estimator restarts the tick counters; the motor board rejects the implausible jump.
    _enc_left = sensing::EncoderSpeed(with_variant(_enc_left.params(), config.speed));
    _enc_right = sensing::EncoderSpeed(with_variant(_enc_right.params(), config.speed));
  }
  if (config.heading != _config.heading) {
    const float yaw = _fusion.yaw_rad();
    const bool had = _fusion.initialised();
    _fusion = estimation::HeadingFusion(fusion_params(config.heading));
    if (had) _fusion.reset(yaw);  // keep the heading: the variant changes the filter, not the world
  }
  _config = config;
  if (_config.heading != Variant::kDefault && _gyro_cal_state == GyroCalibration::kRunning) {
    _gyro_cal_state = GyroCalibration::kOff;
  }
  apply_gyro_bias();
}

void SensorBoard::apply_gyro_bias() {
  const bool calibrated = _gyro_cal_state == GyroCalibration::kDone && _config.heading == Variant::kDefault;
  _gyro.set_bias_rad_s(calibrated ? _gyro_cal.bias_rad_s() : _gyro_bias_rad_s);
}

void SensorBoard::calibrate_gyro(int16_t raw_z) {
  // A stuck MPU6050 repeats one sample: that is not its offset, start the average again.
  if (_gyro.frozen()) {
    _gyro_cal.restart();
    return;
  }
  if (!_gyro_cal.add(raw_z)) return;
  _gyro_cal_state = GyroCalibration::kDone;
  apply_gyro_bias();
  // The offset is now subtracted upstream; what the fusion learned of it meanwhile would count twice.
  _fusion.set_bias_rad_s(0.0f);
}

sensing::SonarReading SensorBoard::sonar(sensing::SonarId id) const {
  sensing::SonarReading r;
  const uint8_t k = static_cast<uint8_t>(id);
  if (k < sensing::kSonarCount && _sonar_seen[k]) {
    r.range_m = _sonar_range_m[k];
    r.status = _sonar_status[k];
  }
  return r;
}

const SensorOutputs& SensorBoard::tick(uint32_t now_us, const SensorInputs& in) {
  _out.sensor_frame_fresh = false;
  _out.gps_frame_fresh = false;
  _out.log_fresh = false;
  _out.fire_sonar = false;
  _out.status_fresh = false;
  _out.status_result = link::DecodeStatus::kOk;

  _clock.advance(now_us);
  if (!_started) {
    _started = true;
    _next_frame_us = now_us;
    _next_log_us = now_us;
    _next_sonar_us = now_us;
  }

  read_status(in);

  // The direction must be known before the edges it applies to are counted.
  const int8_t dl = in.direction_left != 0 ? in.direction_left : status_direction(_out.status.dir_left);
  const int8_t dr = in.direction_right != 0 ? in.direction_right : status_direction(_out.status.dir_right);
  _enc_left.set_direction(dl);
  _enc_right.set_direction(dr);
  const uint8_t nl = in.edges_left_count < SensorInputs::kMaxEdges ? in.edges_left_count : SensorInputs::kMaxEdges;
  const uint8_t nr = in.edges_right_count < SensorInputs::kMaxEdges ? in.edges_right_count : SensorInputs::kMaxEdges;
  for (uint8_t i = 0; i < nl; ++i) _enc_left.add_edge(in.edges_left_us[i]);
  for (uint8_t i = 0; i < nr; ++i) _enc_right.add_edge(in.edges_right_us[i]);
  // The boot calibration needs the robot still: a wheel edge, or the motor board driving a side
  // (forward/backward in its status frame or the HAL's override), ends it for good.
  if (_gyro_cal_state == GyroCalibration::kRunning && (nl > 0 || nr > 0 || dl != 0 || dr != 0)) {
    _gyro_cal_state = GyroCalibration::kAbandoned;
  }

  read_heading(now_us, in);
  read_sonars(now_us, in);
  schedule_sonar(now_us);
  read_gps(now_us, in);
  _line.update(in.ir_left_high, in.ir_middle_high, in.ir_right_high);

  if (time_reached(now_us, _next_frame_us)) {
    _next_frame_us = next_deadline(now_us, _next_frame_us, _frame_period_us);
    send_frame(now_us);
  }
  if (time_reached(now_us, _next_log_us)) {
    _next_log_us = next_deadline(now_us, _next_log_us, _log_period_us);
    write_log(now_us);
  }
  return _out;
}

void SensorBoard::read_status(const SensorInputs& in) {
  if (in.status_size == 0) return;
  link::StatusFrame f;
  const link::DecodeStatus st = in.status_bytes == nullptr
                                    ? link::DecodeStatus::kBadLength
                                    : link::decode_status_frame(in.status_bytes, in.status_size, &f);
  _status_link.record(st, f.seq);
  _out.status_result = st;
  if (st != link::DecodeStatus::kOk) return;
  _out.status = f;
  _out.status_fresh = true;
}

bool SensorBoard::gyro_ok(uint32_t now_us) const {
  return _have_gyro && (now_us - _gyro_us) <= _gyro_timeout_us && !_gyro.frozen();
}

bool SensorBoard::compass_ok(uint32_t now_us) const {
  const sensing::CompassReading& r = _compass.reading();
  return _have_compass && (now_us - _compass_us) <= _compass_timeout_us && r.valid && !r.disturbed;
}

void SensorBoard::read_heading(uint32_t now_us, const SensorInputs& in) {
  if (in.gyro_fresh) {
    _gyro.update(in.gyro_z_raw);
    _have_gyro = true;
    _gyro_us = now_us;
    if (_gyro_cal_state == GyroCalibration::kRunning) calibrate_gyro(in.gyro_z_raw);
  }
  if (in.compass_fresh) {
    _compass.update(in.mag_x_raw, in.mag_y_raw, in.mag_z_raw);
    _have_compass = true;
    _compass_us = now_us;
    _compass_pending = true;  // used by the next fusion step, which may come in a later tick
  }
  // The fusion steps on every gyro sample; without a working gyro, on compass samples with the
  // encoder yaw rate instead (worse, but a frozen MPU6050 must not freeze the heading).
  const bool gyro_good = gyro_ok(now_us);
  const bool step = gyro_good ? in.gyro_fresh : in.compass_fresh;
  if (!step) return;
  float rate_rad_s;
  if (gyro_good) {
    rate_rad_s = _gyro.rate_rad_s();
  } else {
    rate_rad_s = estimation::odometry_yaw_rate_rad_s(_enc_left.speed_m_s(), _enc_right.speed_m_s(), _alpha, _track_m);
    if (!(_alpha > 0.0f) || !(_track_m > 0.0f) || isnan(rate_rad_s)) rate_rad_s = 0.0f;
  }
  const float dt_s = _have_fusion ? static_cast<float>(now_us - _fusion_us) * 1e-6f : 0.0f;
  const bool compass_good = _compass_pending && compass_ok(now_us);
  _compass_pending = false;
  _fusion.step(rate_rad_s, _compass.reading().yaw_rad, compass_good, dt_s);
  _have_fusion = true;
  _fusion_us = now_us;
}

void SensorBoard::read_sonars(uint32_t now_us, const SensorInputs& in) {
  for (uint8_t k = 0; k < sensing::kSonarCount; ++k) {
    if (!in.echo_fresh[k]) continue;
    const sensing::SonarReading r = sensing::sonar_reading(in.echo_us[k], _sonar_params);
    _sonar_range_m[k] = r.range_m;
    _sonar_status[k] = r.status;
    _sonar_us[k] = now_us;
    _sonar_seen[k] = true;
  }
}

void SensorBoard::schedule_sonar(uint32_t now_us) {
  if (!time_reached(now_us, _next_sonar_us)) return;
  _next_sonar_us = next_deadline(now_us, _next_sonar_us, _sonar_period_us);
  _out.fire_sonar = true;
  _out.sonar_to_fire = static_cast<sensing::SonarId>(_next_sonar);
  _next_sonar = static_cast<uint8_t>((_next_sonar + 1u) % sensing::kSonarCount);
}

void SensorBoard::read_gps(uint32_t now_us, const SensorInputs& in) {
  (void)now_us;
  if (in.gps_size == 0 || in.gps_bytes == nullptr) return;
  _nmea.feed_buffer(in.gps_bytes, in.gps_size);
  const sensing::NmeaFix& fix = _nmea.fix();
  if (fix.position_updates == _gps_updates) return;
  _gps_updates = fix.position_updates;
  // GGA and RMC of one epoch both write the position: send one frame per epoch, not one per sentence.
  const uint32_t tod = fix.time.valid ? time_of_day_ms(fix.time) : 0xFFFFFFFFu;
  const bool same_epoch = _have_fix && tod != 0xFFFFFFFFu && tod == _fix_time_ms &&
                          fix.position.lat_e7 == _fix_position.lat_e7 && fix.position.lon_e7 == _fix_position.lon_e7;
  if (same_epoch) return;
  _have_fix = true;
  _fix_time_ms = tod;
  _fix_position = fix.position;
  _fix_clock_ms = _clock.ms();

  link::GpsFrame g;
  g.seq = _seq;
  g.t_ms = _clock.ms();
  g.lat_e7 = fix.position.lat_e7;
  g.lon_e7 = fix.position.lon_e7;
  g.quality = fix.quality;
  g.satellites = fix.satellites;
  g.hdop = fix.hdop;
  g.age_ms = 0;  // the sentence completed in this tick's bytes
  const size_t n = link::encode_gps_frame(g, _out.gps_frame, sizeof _out.gps_frame);
  if (n == 0) return;
  _out.gps_frame_size = static_cast<uint8_t>(n);
  _out.gps_frame_fresh = true;
  _seq = static_cast<uint8_t>(_seq + 1u);
  ++_frames_sent;
}

void SensorBoard::fill_frame(uint32_t now_us, link::SensorFrame* f) const {
  f->seq = _seq;
  f->t_ms = _clock.ms();
  f->v_left_m_s = _enc_left.speed_m_s();
  f->v_right_m_s = _enc_right.speed_m_s();
  f->ticks_left = static_cast<int16_t>(static_cast<uint16_t>(static_cast<uint32_t>(_enc_left.ticks()) & 0xFFFFu));
  f->ticks_right = static_cast<int16_t>(static_cast<uint16_t>(static_cast<uint32_t>(_enc_right.ticks()) & 0xFFFFu));
  f->yaw_rate_rad_s = _fusion.rate_rad_s();
  f->yaw_rad = _fusion.yaw_rad();
  f->compass_yaw_rad = _compass.reading().yaw_rad;
  f->compass_valid = compass_ok(now_us);
  f->gyro_valid = gyro_ok(now_us);
  float* ranges[sensing::kSonarCount] = {&f->sonar_left_m, &f->sonar_middle_m, &f->sonar_right_m};
  link::SonarStatus* status[sensing::kSonarCount] = {&f->sonar_left_status, &f->sonar_middle_status,
                                                     &f->sonar_right_status};
  for (uint8_t k = 0; k < sensing::kSonarCount; ++k) {
    const bool fresh = _sonar_seen[k] && (now_us - _sonar_us[k]) <= _sonar_stale_us;
    *ranges[k] = fresh ? _sonar_range_m[k] : 0.0f;
    *status[k] = fresh ? to_link(_sonar_status[k]) : link::SonarStatus::kNoEcho;
  }
  f->line_code = _line.state().code();
}

void SensorBoard::send_frame(uint32_t now_us) {
  _enc_left.update(now_us);
  _enc_right.update(now_us);
  link::SensorFrame f;
  fill_frame(now_us, &f);
  const size_t n = link::encode_sensor_frame(f, _out.sensor_frame, sizeof _out.sensor_frame);
  if (n == 0) return;
  _out.sensor_frame_size = static_cast<uint8_t>(n);
  _out.sensor_frame_fresh = true;
  _seq = static_cast<uint8_t>(_seq + 1u);
  ++_frames_sent;
}

void SensorBoard::write_log(uint32_t now_us) {
  _enc_left.update(now_us);
  _enc_right.update(now_us);
  link::SensorFrame f;
  fill_frame(now_us, &f);
  log::LogRecord r;
  r.t_ms = f.t_ms;
  r.v_left_m_s = f.v_left_m_s;
  r.v_right_m_s = f.v_right_m_s;
  r.ticks_left = _enc_left.ticks();
  r.ticks_right = _enc_right.ticks();
  r.yaw_rate_rad_s = f.yaw_rate_rad_s;
  r.yaw_rad = f.yaw_rad;
  r.compass_yaw_rad = f.compass_yaw_rad;
  r.compass_valid = f.compass_valid;
  r.gyro_valid = f.gyro_valid;
  r.sonar_left_m = f.sonar_left_m;
  r.sonar_middle_m = f.sonar_middle_m;
  r.sonar_right_m = f.sonar_right_m;
  r.sonar_left_status = static_cast<uint8_t>(f.sonar_left_status);
  r.sonar_middle_status = static_cast<uint8_t>(f.sonar_middle_status);
  r.sonar_right_status = static_cast<uint8_t>(f.sonar_right_status);
  r.line_code = f.line_code;
  const sensing::NmeaFix& fix = _nmea.fix();
  if (_have_fix) {
    r.gps_lat_e7 = _fix_position.lat_e7;
    r.gps_lon_e7 = _fix_position.lon_e7;
    r.gps_age_ms = _clock.ms() - _fix_clock_ms;
  } else {
    r.gps_age_ms = 0xFFFFFFFFu;
  }
  r.gps_quality = fix.quality;
  r.gps_satellites = fix.satellites;
  r.gps_hdop = fix.hdop;
  const link::StatusFrame& s = _out.status;
  r.est_x_m = s.x_m;
  r.est_y_m = s.y_m;
  r.est_yaw_rad = s.yaw_rad;
  r.cmd_v_m_s = s.v_cmd_m_s;
  r.cmd_yaw_rate_rad_s = s.yaw_rate_cmd_rad_s;
  r.pwm_left = s.pwm_left;
  r.pwm_right = s.pwm_right;
  r.dir_left = static_cast<uint8_t>(s.dir_left);
  r.dir_right = static_cast<uint8_t>(s.dir_right);
  r.mode = static_cast<uint8_t>(s.mode);
  r.observer = static_cast<uint8_t>(s.observer);
  r.failsafe = s.failsafe;
  r.guidance_state = s.guidance_state;
  r.target_x_m = s.target_x_m;
  r.target_y_m = s.target_y_m;
  r.link_lost = _status_link.counters().lost;
  r.link_rejected = _status_link.counters().rejected();
  const size_t n = log::format_row(r, _out.log_line, sizeof _out.log_line);
  _out.log_size = static_cast<uint16_t>(n);
  _out.log_fresh = n > 0;
  if (n > 0) ++_log_rows;
}

}  // namespace app
}  // namespace rover
