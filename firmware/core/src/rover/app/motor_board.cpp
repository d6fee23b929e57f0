// SPDX-License-Identifier: MIT
#include "rover/app/motor_board.h"

#include <math.h>
#include <string.h>

#include "rover/log/fixed_text.h"
#include "rover/math/angle.h"
#include "rover/util/flash.h"
#include "rover/util/quantize.h"
#include "rover/util/scalar.h"

namespace rover {
namespace app {

#if defined(__AVR__)
static_assert(sizeof(MotorBoard) <= kMotorBoardRamBudget, "MotorBoard outgrew its AVR RAM budget");
#endif

namespace {

control::CascadeVariant cascade_variant(Variant v) {
  return v == Variant::kSeed ? control::CascadeVariant::kSeed : control::CascadeVariant::kDefault;
}

guidance::FieldVariant field_variant(Variant v) {
  return v == Variant::kSeed ? guidance::FieldVariant::kSeed : guidance::FieldVariant::kDefault;
}

guidance::LineVariant line_variant(Variant v) {
  return v == Variant::kSeed ? guidance::LineVariant::kSeed : guidance::LineVariant::kDefault;
}

link::MotorDirection to_link(control::MotorDirection d) {
  switch (d) {
    case control::MotorDirection::kForward: return link::MotorDirection::kForward;
    case control::MotorDirection::kBackward: return link::MotorDirection::kBackward;
    case control::MotorDirection::kBrake: break;
  }
  return link::MotorDirection::kBrake;
}

MotorSide to_side(const control::SideCommand& c) {
  MotorSide s;
  s.direction = to_link(c.direction);
  s.pwm = s.direction == link::MotorDirection::kBrake ? 0 : c.pwm;
  return s;
}

// In flash (ROVER_PSTR), like every string format_lcd writes.
const char* observer_tag(link::ObserverKind o) {
  switch (o) {
    case link::ObserverKind::kDeadReckoning: return ROVER_PSTR("DR");
    case link::ObserverKind::kKalman: return ROVER_PSTR("KF");
    case link::ObserverKind::kEkf: return ROVER_PSTR("EKF");
    case link::ObserverKind::kLocator: return ROVER_PSTR("LOC");
  }
  return ROVER_PSTR("?");
}

/// Pad with spaces to exactly kLcdColumns characters (the LCD keeps old characters otherwise).
void pad_line(char* line) {
  size_t n = strlen(line);
  while (n < kLcdColumns) line[n++] = ' ';
  line[kLcdColumns] = '\0';
}

}  // namespace

bool MotorInputs::add_frame(const uint8_t* data, size_t size) {
  if (frame_count >= kMaxFrames) return false;
  Frame& f = frames[frame_count++];
  const size_t n = size < link::kMaxFrameSize ? size : link::kMaxFrameSize;
  if (data != nullptr && n > 0) memcpy(f.bytes, data, n);
  f.size = static_cast<uint16_t>(size < 0xFFFFu ? size : 0xFFFFu);
  if (data == nullptr) f.size = 0;
  return true;
}

const char* guidance_state_name(link::Mode mode, uint8_t guidance_state) {
  if (mode == link::Mode::kTarget) {
    return guidance_state <= static_cast<uint8_t>(guidance::FieldMode::kReached)
               ? guidance::field_mode_name(static_cast<guidance::FieldMode>(guidance_state))
               : "?";
  }
  return guidance_state < guidance::kLineStateCount
             ? guidance::line_state_name(static_cast<guidance::LineState>(guidance_state))
             : "?";
}

const char* guidance_state_name_flash(link::Mode mode, uint8_t guidance_state) {
  if (mode == link::Mode::kTarget) {
    return guidance_state <= static_cast<uint8_t>(guidance::FieldMode::kReached)
               ? guidance::field_mode_name_flash(static_cast<guidance::FieldMode>(guidance_state))
               : ROVER_PSTR("?");
  }
  return guidance_state < guidance::kLineStateCount
             ? guidance::line_state_name_flash(static_cast<guidance::LineState>(guidance_state))
             : ROVER_PSTR("?");
}

void format_lcd(const link::StatusFrame& s, uint8_t line_code, char* line1, char* line2) {
  {
    log::TextWriter w(line1, kLcdColumns + 1u);
    w.put_flash_str(s.mode == link::Mode::kLine ? ROVER_PSTR("LIN ") : ROVER_PSTR("TGT "));
    w.put_flash_str(observer_tag(s.observer));
    w.put_char(' ');
    w.put_flash_str(s.failsafe ? ROVER_PSTR("FAILSAFE") : guidance_state_name_flash(s.mode, s.guidance_state));
  }
  pad_line(line1);
  {
    log::TextWriter w(line2, kLcdColumns + 1u);
    if (s.mode == link::Mode::kLine) {
      w.put_flash_str(ROVER_PSTR("IR "));
      w.put_char((line_code & 4u) != 0 ? '1' : '0');
      w.put_char((line_code & 2u) != 0 ? '1' : '0');
      w.put_char((line_code & 1u) != 0 ? '1' : '0');
      w.put_char(' ');
    }
    w.put_fixed(util::round_to_i32(s.x_m * 10.0f), 1);
    w.put_char(',');
    w.put_fixed(util::round_to_i32(s.y_m * 10.0f), 1);
    if (s.mode == link::Mode::kTarget) {
      const float d = sqrtf(util::square(s.target_x_m - s.x_m) + util::square(s.target_y_m - s.y_m));
      w.put_flash_str(ROVER_PSTR(" d"));
      w.put_fixed(util::round_to_i32(d * 100.0f), 2);
    }
  }
  pad_line(line2);
}

MotorBoard::MotorBoard(const BoardConfig& config, const MotorBoardParams& params)
    : _config(config), _params(params), _dist_per_edge_m(sensing::distance_per_edge_m(params.encoder)) {
  for (uint8_t k = 0; k < sensing::kSonarCount; ++k) {
    const float a = _params.sonars.mount(static_cast<sensing::SonarId>(k)).yaw_rad;
    _sonar_cos[k] = cosf(a);
    _sonar_sin[k] = sinf(a);
  }
  configure(config);
}

void MotorBoard::configure(const BoardConfig& config) {
  _config = config;
  const bool seed = config.estimator == Variant::kSeed;
  _dr = estimation::DeadReckoning(seed ? estimation::DeadReckoning::seed_params()
                                       : estimation::DeadReckoning::default_params());
  _kf = estimation::KalmanXy(seed ? estimation::KalmanXy::seed_params() : estimation::KalmanXy::default_params());
  _ekf = estimation::Ekf(seed ? estimation::Ekf::seed_params() : estimation::Ekf::default_params());
  _locator = estimation::GpsLocator(seed ? estimation::GpsLocator::seed_params()
                                         : estimation::GpsLocator::default_params());
  _field = guidance::PotentialField(guidance::potential_field_params(field_variant(config.guidance)));
  _line = guidance::LineFollower(guidance::line_follower_params(line_variant(config.guidance)));
  _cascade = control::Cascade(control::cascade_params(cascade_variant(config.control)));
  _geo.set_origin(sensing::GeoPoint(config.origin_lat_e7, config.origin_lon_e7));

  _started = false;
  _have_prev = false;
  _acc_left_m = _acc_right_m = _acc_yaw_rad = _acc_dt_s = 0.0f;
  _acc_frames = 0;
  _gps_pending = false;
  _compass_pending = false;
  _guidance_state = 0;
  _control = control::CascadeOutput();
  // A new run waits for fresh frames before it drives.
  if (!_failsafe) {
    _failsafe = true;
    _out.events.failsafe_entered = true;
  }
  _valid_run = 0;
  brake();
  encode_status();
}

CommandResult MotorBoard::command(const char* line, size_t len) {
  BoardConfig c = _config;
  const CommandResult r = apply_command(line, len, &c);
  if (r == CommandResult::kOk) configure(c);
  return r;
}

estimation::Pose MotorBoard::pose() const {
  switch (_config.observer) {
    case link::ObserverKind::kKalman: return _kf.pose();
    case link::ObserverKind::kEkf: return _ekf.pose();
    case link::ObserverKind::kLocator: return _locator.pose();
    case link::ObserverKind::kDeadReckoning: break;
  }
  return _dr.pose();
}

void MotorBoard::observer_reset(const estimation::Pose& pose) {
  _dr.reset(pose);
  _kf.reset(pose);
  _ekf.reset(pose);
  _locator.reset(pose);
}

void MotorBoard::observer_predict(float v_m_s, float yaw_rate_rad_s, float dt_s) {
  switch (_config.observer) {
    case link::ObserverKind::kKalman: _kf.predict(v_m_s, yaw_rate_rad_s, dt_s); return;
    case link::ObserverKind::kEkf: _ekf.predict(v_m_s, yaw_rate_rad_s, dt_s); return;
    case link::ObserverKind::kLocator: _locator.predict(v_m_s, yaw_rate_rad_s, dt_s); return;
    case link::ObserverKind::kDeadReckoning: break;
  }
  _dr.predict(v_m_s, yaw_rate_rad_s, dt_s);
}

void MotorBoard::observer_heading(const link::SensorFrame& f) {
  switch (_config.observer) {
    case link::ObserverKind::kKalman: _kf.update_heading(f.yaw_rad); return;
    case link::ObserverKind::kEkf:
      // The EKF fuses the compass itself (MODEL.md section 12); its heading input is the gyro.
      // The compass update (and the prediction's covariance propagation, which it needs) comes
      // after this frame's control step, in the next ticks: ~1.5 ms out of the step on the AVR.
      // The filter's sequence of operations and values are unchanged; the control step sees the
      // pose before this frame's compass correction (a gain of ~0.01 on a heading innovation).
      if (f.compass_valid) {
        _pending_compass_yaw_rad = f.compass_yaw_rad;
        _compass_pending = true;
      }
      return;
    case link::ObserverKind::kLocator: _locator.update_heading(f.yaw_rad); return;
    case link::ObserverKind::kDeadReckoning: break;
  }
  _dr.update_heading(f.yaw_rad);
}

bool MotorBoard::observer_pending() const { return _ekf.unsettled() || _compass_pending || _gps_pending; }

bool MotorBoard::deferred_step() {
  // In the order the original step did them: the prediction's covariance, the compass, the fix.
  if (_ekf.unsettled()) {
    _ekf.settle();
    return true;
  }
  if (_compass_pending) {
    _compass_pending = false;
    _ekf.update_heading(_pending_compass_yaw_rad);
    return true;
  }
  if (_gps_pending) {
    _gps_pending = false;
    on_gps_frame(_pending_gps);
    return true;
  }
  // The guidance's memory upkeep and summary for the next step (PotentialField::deferred_step()).
  return _field.deferred_step();
}

void MotorBoard::finish_deferred() {
  while (deferred_step()) {
  }
}

bool MotorBoard::observer_gps(float x_m, float y_m, float sigma_m) {
  switch (_config.observer) {
    case link::ObserverKind::kKalman: return _kf.update_gps(x_m, y_m, sigma_m);
    case link::ObserverKind::kEkf: return _ekf.update_gps(x_m, y_m, sigma_m);
    case link::ObserverKind::kLocator: return _locator.update_gps(x_m, y_m, sigma_m);
    case link::ObserverKind::kDeadReckoning: break;
  }
  return _dr.update_gps(x_m, y_m, sigma_m);
}

const MotorOutputs& MotorBoard::tick(uint32_t now_us, const MotorInputs& in) {
  _out.events = MotorEvents();
  _out.status_fresh = false;
  _out.lcd_fresh = false;
  _out.control_ran = false;
  _clock.advance(now_us);
  // Work moved out of the last control step, one piece per tick without frames (the loop runs at
  // ~1 kHz, frames come every 20 ms); a frame finishes it first, so the order never changes.
  if (in.frame_count == 0) deferred_step();

  const uint8_t n = in.frame_count < MotorInputs::kMaxFrames ? in.frame_count : MotorInputs::kMaxFrames;
  for (uint8_t i = 0; i < n; ++i) handle_frame(now_us, in.frames[i].bytes, in.frames[i].size);

  const bool timed_out = !_have_valid || (now_us - _last_valid_us) > _params.failsafe_timeout_us;
  if (timed_out) {
    _valid_run = 0;
    if (!_failsafe) enter_failsafe();
  }
  _out.failsafe = _failsafe;
  update_lcd(now_us);
  return _out;
}

void MotorBoard::handle_frame(uint32_t now_us, const uint8_t* bytes, uint16_t size) {
  if (size == 0 || size > link::kMaxFrameSize) {
    _link.record(link::DecodeStatus::kBadLength, 0);
    return;
  }
  // A repeated sequence number is an intact copy of a frame already used (a re-sent transfer): it
  // proves nothing about the sender being alive now and must not be integrated twice.
  // Decoding as a sensor frame first, not link::check_frame() and then the decoder: both check the
  // CRC, and the sensor frame (every 20 ms) is then checked once (~0.1 ms on the AVR). The
  // statuses recorded are the same: the decoders run check_frame() and then compare the type.
  link::SensorFrame f;
  link::DecodeStatus st = link::decode_sensor_frame(bytes, size, &f);
  if (st == link::DecodeStatus::kOk) {
    const bool duplicate = _link.has_seq() && _link.last_seq() == f.seq;
    _link.record(st, f.seq);
    if (!duplicate) on_sensor_frame(now_us, f);
    return;
  }
  if (st != link::DecodeStatus::kBadType) {
    _link.record(st, 0);
    return;
  }
  link::GpsFrame g;
  st = link::decode_gps_frame(bytes, size, &g);
  if (st != link::DecodeStatus::kOk) {
    _link.record(st, 0);  // kBadType: e.g. our own status frame echoed back
    return;
  }
  const bool duplicate = _link.has_seq() && _link.last_seq() == g.seq;
  _link.record(st, g.seq);
  if (duplicate) return;
  // A fix that arrives after this tick's control step (or behind deferred work) waits for a later
  // tick: the observer sees the same sequence of updates (the next prediction comes with the next
  // sensor frame) and no tick carries both the control step and the GPS update.
  // (The guidance's deferred memory work does not touch the observer: a fix need not wait for it.)
  if (_out.control_ran || observer_pending()) {
    if (_gps_pending) finish_deferred();  // two fixes queued: keep their order
    _pending_gps = g;
    _gps_pending = true;
  } else {
    on_gps_frame(g);
  }
}

void MotorBoard::on_sensor_frame(uint32_t now_us, const link::SensorFrame& f) {
  finish_deferred();  // the previous frame's observer updates come before this frame's
  _have_valid = true;
  _last_valid_us = now_us;
  if (_valid_run < 255u) ++_valid_run;
  if (!_started) start_run(f);

  // The period comes from the sender's clock: it is when the measurements were taken.
  const uint32_t gap_ms = f.t_ms - _prev_t_ms;
  const bool continuous = _have_prev && gap_ms > 0 && gap_ms <= _params.max_frame_gap_ms;
  const float dt_s = continuous ? static_cast<float>(gap_ms) * 1e-3f
                                : static_cast<float>(_params.nominal_period_us) * 1e-6f;
  if (continuous) odometry(f);
  _frame = f;
  _have_prev = true;
  _prev_t_ms = f.t_ms;
  _prev_ticks_left = f.ticks_left;
  _prev_ticks_right = f.ticks_right;

  if (_failsafe && _valid_run >= _params.resume_frames) {
    _failsafe = false;
    _out.events.failsafe_left = true;
    _cascade.reset();
  }
  if (_failsafe) {
    encode_status();  // the pose keeps being tracked while the motors are braked
    return;
  }
  control_step(now_us, f, dt_s);
}

void MotorBoard::start_run(const link::SensorFrame& f) {
  estimation::Pose p0;
  p0.yaw_rad = f.yaw_rad;
  observer_reset(p0);
  if (_config.target_kind == TargetKind::kGps) {
    _target = _geo.to_local(sensing::GeoPoint(_config.target_lat_e7, _config.target_lon_e7));
  } else {
    // Relative target: x ahead, y left of the start pose.
    _target = math::Vec2(_config.target_x_m, _config.target_y_m).rotated(f.yaw_rad);
  }
  _field.reset();
  _line.reset();
  _odometer_m = 0.0f;
  _cascade.reset();
  _started = true;
}

void MotorBoard::odometry(const link::SensorFrame& f) {
  const float dt_s = static_cast<float>(f.t_ms - _prev_t_ms) * 1e-3f;
  const float dl = static_cast<float>(link::tick_delta(f.ticks_left, _prev_ticks_left)) * _dist_per_edge_m;
  const float dr = static_cast<float>(link::tick_delta(f.ticks_right, _prev_ticks_right)) * _dist_per_edge_m;
  const float max_m = _params.max_odometry_speed_m_s * dt_s;
  if (fabsf(dl) > max_m || fabsf(dr) > max_m) return;  // counter restart on the sensor board
  // The fused heading's change is what the sensor board integrated (gyro, or the encoder yaw
  // rate while the gyro is out), in the frame the observer's heading lives in.
  _acc_yaw_rad += math::angle_diff_rad(f.yaw_rad, _frame.yaw_rad);
  _odometer_m += 0.5f * (dl + dr);
  _acc_left_m += dl;
  _acc_right_m += dr;
  _acc_dt_s += dt_s;
  ++_acc_frames;
  const uint8_t every = _params.odometry_every_frames > 0 ? _params.odometry_every_frames : 1u;
  if (_acc_frames < every) return;
  const float inv_dt = 1.0f / _acc_dt_s;  // one division for both rates (~30 us each on the AVR)
  const float v_m_s = 0.5f * (_acc_left_m + _acc_right_m) * inv_dt;
  const float yaw_rate = _acc_yaw_rad * inv_dt;
  observer_predict(v_m_s, yaw_rate, _acc_dt_s);
  observer_heading(f);
  _acc_left_m = _acc_right_m = _acc_yaw_rad = _acc_dt_s = 0.0f;
  _acc_frames = 0;
}

void MotorBoard::on_gps_frame(const link::GpsFrame& g) {
  if (_config.environment != Environment::kOutdoor || !_started) return;
  if (g.quality < _params.min_gps_quality || g.age_ms > _params.max_gps_age_ms) return;
  const math::Vec2 p = _geo.to_local(sensing::GeoPoint(g.lat_e7, g.lon_e7));
  const float sigma_m = isnan(g.hdop) ? 0.0f : estimation::gps_sigma_from_hdop(g.hdop, _params.gps_uere_m);
  if (observer_gps(p.x, p.y, sigma_m)) ++_gps_used;
}

void MotorBoard::control_step(uint32_t now_us, const link::SensorFrame& f, float dt_s) {
  const control::CascadeSetpoint sp =
      _config.mode == link::Mode::kLine ? line_guidance(now_us, f) : target_guidance(now_us, f);
  control::CascadeMeasurement m;
  m.yaw_rad = pose().yaw_rad;
  m.yaw_rate_rad_s = f.yaw_rate_rad_s;
  const float inv_r = _cascade.allocator().inv_radius_per_m();  // computed with the parameters
  m.wheel_left_rad_s = f.v_left_m_s * inv_r;
  m.wheel_right_rad_s = f.v_right_m_s * inv_r;
  _control = _cascade.update(sp, m, dt_s);
  _out.left = to_side(_control.left);
  _out.right = to_side(_control.right);
  _out.control_ran = true;
  ++_control_steps;
  encode_status();
}

control::CascadeSetpoint MotorBoard::target_guidance(uint32_t now_us, const link::SensorFrame& f) {
  const estimation::Pose pose_now = pose();
  const math::Vec2 p(pose_now.x_m, pose_now.y_m);
  const float ranges[sensing::kSonarCount] = {f.sonar_left_m, f.sonar_middle_m, f.sonar_right_m};
  const link::SonarStatus status[sensing::kSonarCount] = {f.sonar_left_status, f.sonar_middle_status,
                                                          f.sonar_right_status};
  // The echoes go to the guidance in the body frame: mount offset + range (cos, sin)(mount yaw),
  // with the mounts' cos/sin from the constructor (sensing::sonar_world_point() would make 12
  // transcendental calls for three echoes, ~1.3 ms on the AVR). The yaw's cos/sin come from the
  // EKF's prediction when it has them.
  float c, s;
  if (_config.observer != link::ObserverKind::kEkf || !_ekf.heading_cos_sin(&c, &s)) {
    c = cosf(pose_now.yaw_rad);
    s = sinf(pose_now.yaw_rad);
  }
  guidance::BodyEcho echoes[sensing::kSonarCount];
  uint8_t n = 0;
  for (uint8_t k = 0; k < sensing::kSonarCount; ++k) {
    if (status[k] != link::SonarStatus::kOk) continue;
    const sensing::SonarMount& mount = _params.sonars.mount(static_cast<sensing::SonarId>(k));
    echoes[n].offset_m = math::Vec2(mount.x_m + ranges[k] * _sonar_cos[k], mount.y_m + ranges[k] * _sonar_sin[k]);
    echoes[n].bearing_rad = mount.yaw_rad;
    ++n;
  }
  const guidance::FieldCommand cmd = _field.update_body(p, pose_now.yaw_rad, c, s, _target, echoes, n, now_us);
  if (cmd.escape_started) _out.events.escape_started = true;
  if (cmd.reached) _out.events.target_reached = true;
  _guidance_state = static_cast<uint8_t>(cmd.mode);
  control::CascadeSetpoint sp;
  if (cmd.mode == guidance::FieldMode::kReached) {
    sp.mode = control::CascadeMode::kStop;
    return sp;
  }
  sp.mode = control::CascadeMode::kHeading;
  sp.speed_m_s = cmd.speed_m_s;
  sp.heading_rad = cmd.heading_rad;
  return sp;
}

control::CascadeSetpoint MotorBoard::line_guidance(uint32_t now_us, const link::SensorFrame& f) {
  guidance::LineInputs li;
  li.line_bits = f.line_code;
  li.yaw_rad = pose().yaw_rad;
  li.odometer_m = _odometer_m;
  const guidance::LineState before = _line.state();
  const guidance::LineCommand cmd = _line.step(li, now_us);
  if (cmd.state == guidance::LineState::kLost && before != guidance::LineState::kLost) _out.events.line_lost = true;
  _guidance_state = static_cast<uint8_t>(cmd.state);
  control::CascadeSetpoint sp;
  if (cmd.stop) {
    sp.mode = control::CascadeMode::kStop;
    return sp;
  }
  sp.mode = control::CascadeMode::kYawRate;
  sp.speed_m_s = cmd.speed_m_s;
  sp.yaw_rate_rad_s = cmd.yaw_rate_rad_s;
  return sp;
}

void MotorBoard::enter_failsafe() {
  _failsafe = true;
  _out.events.failsafe_entered = true;
  brake();
  encode_status();
}

void MotorBoard::brake() {
  _out.left = MotorSide();
  _out.right = MotorSide();
  _control = control::CascadeOutput();
  _cascade.reset();
}

void MotorBoard::encode_status() {
  link::StatusFrame s;
  s.seq = _status_seq;
  s.ack_seq = _link.last_seq();
  s.t_ms = _clock.ms();
  const estimation::Pose p = pose();
  s.x_m = p.x_m;
  s.y_m = p.y_m;
  s.yaw_rad = p.yaw_rad;
  s.v_cmd_m_s = _control.wheels.speed_m_s;
  s.yaw_rate_cmd_rad_s = _control.yaw_rate_cmd_rad_s;
  s.pwm_left = _out.left.pwm;
  s.pwm_right = _out.right.pwm;
  s.dir_left = _out.left.direction;
  s.dir_right = _out.right.direction;
  s.mode = _config.mode;
  s.observer = _config.observer;
  s.failsafe = _failsafe;
  s.guidance_state = _guidance_state;
  s.target_x_m = _target.x;
  s.target_y_m = _target.y;
  const size_t n = link::encode_status_frame(s, _out.status_frame, sizeof _out.status_frame);
  if (n == 0) return;
  _out.status_frame_size = static_cast<uint8_t>(n);
  _out.status_fresh = true;
  _status_seq = static_cast<uint8_t>(_status_seq + 1u);
}

void MotorBoard::update_lcd(uint32_t now_us) {
  if (!_lcd_started) {
    _lcd_started = true;
    _next_lcd_us = now_us;
  }
  if (!time_reached(now_us, _next_lcd_us)) return;
  // Not in a tick that ran the control step: the display can wait a loop pass (~0.3 ms), and the
  // step is what bounds the loop's worst case (~0.4 ms of text and a status decode on the AVR).
  // Unless it is a whole period late: a caller whose every tick carries a frame.
  if (_out.control_ran && !time_reached(now_us, _next_lcd_us + _params.lcd_period_us)) return;
  _next_lcd_us = next_deadline(now_us, _next_lcd_us, _params.lcd_period_us);
  link::StatusFrame s;
  if (link::decode_status_frame(_out.status_frame, _out.status_frame_size, &s) != link::DecodeStatus::kOk) return;
  format_lcd(s, _frame.line_code, _out.lcd_line1, _out.lcd_line2);
  _out.lcd_fresh = true;
}

}  // namespace app
}  // namespace rover
