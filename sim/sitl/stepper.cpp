// SPDX-License-Identifier: MIT
#include "sim/sitl/stepper.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sim/util/rng.h"

namespace rover {
namespace sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

const SimConfig& validated(const SimConfig& config) {
  validate(config);
  return config;
}

/// Independent stream k of the run's seed (0 sensors, 1 link to the motor board, 2 link back).
std::uint64_t stream_seed(std::uint64_t seed, int k) {
  std::uint64_t s = seed;
  std::uint64_t out = 0;
  for (int i = 0; i <= k; ++i) out = splitmix64(&s);
  return out;
}

std::uint64_t to_us(double t_s) { return static_cast<std::uint64_t>(std::llround(t_s * 1e6)); }

double wrap(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

SideCommand side_command(const rover::app::MotorSide& s) {
  switch (s.direction) {
    case link::MotorDirection::kForward: return SideCommand{static_cast<double>(s.pwm), +1, false};
    case link::MotorDirection::kBackward: return SideCommand{static_cast<double>(s.pwm), -1, false};
    case link::MotorDirection::kRelease: return SideCommand{0.0, +1, true};
    case link::MotorDirection::kBrake: break;
  }
  // Both half-bridges on the same rail: the motor is shorted, i.e. driven at 0 V (motor damping).
  return SideCommand{0.0, +1, false};
}

/// CPU time of the calling thread [s].
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool same_command(const SideCommand& a, const SideCommand& b) {
  return a.pwm == b.pwm && a.direction == b.direction && a.release == b.release;
}

std::string fmt_xy(double x, double y) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << "x_m=" << x << " y_m=" << y;
  return os.str();
}

}  // namespace

Stepper::Stepper(const SimConfig& config)
    : _config(validated(config)),
      _plant(_config.plant, _config.friction),
      _suite(_config.world, _config.noise, _config.sensor_faults, stream_seed(_config.seed, 0)),
      _sensor_board(_config.board, _config.sensor_board),
      _motor_board(_config.board, _config.motor_board),
      _to_motor(_config.link, stream_seed(_config.seed, 1)),
      _to_sensor(_config.link, stream_seed(_config.seed, 2)) {
  _plant.reset(_config.initial);
  _dt_us = std::max<std::uint64_t>(1, to_us(_config.physics_dt_s));
  _board_us = std::max<std::uint64_t>(1, to_us(_config.board_period_s));
  _record_us = _config.record_period_s > 0.0 ? std::max<std::uint64_t>(1, to_us(_config.record_period_s)) : _board_us;
  _duration_us = to_us(_config.duration_s);
  _wheel_radius_m = _config.plant.wheel_radius_m;

  const World& w = _config.world;
  _has_obstacles = !w.boxes.empty() || !w.circles.empty() || !w.walls.empty();
  _has_tape = !w.tapes.empty();
  _line_mode = _config.board.mode == link::Mode::kLine;
  if (_line_mode) {
    _target_x = _target_y = kNaN;
  } else {
    world_target_m(_config, &_target_x, &_target_y);
  }
  _tol2 = _config.target_tolerance_m * _config.target_tolerance_m;
  _result.target_x_m = _target_x;
  _result.target_y_m = _target_y;
  // The motor board starts its pose at (0, 0) of its frame: the start point indoors, the GPS
  // origin outdoors (a board origin other than the world's shifts that frame).
  if (_config.board.environment == rover::app::Environment::kOutdoor) {
    SimConfig probe = _config;
    probe.board.target_kind = rover::app::TargetKind::kGps;
    probe.board.target_lat_e7 = _config.board.origin_lat_e7;
    probe.board.target_lon_e7 = _config.board.origin_lon_e7;
    world_target_m(probe, &_result.est_offset_x_m, &_result.est_offset_y_m);
  } else {
    _result.est_offset_x_m = _config.initial.x_m;
    _result.est_offset_y_m = _config.initial.y_m;
  }
  if (_config.record_log) {
    char header[log::kHeaderChars + 1];
    const std::size_t n = log::format_header(header, sizeof header);
    if (n > 0) _result.log_lines.emplace_back(header, n);
  }
  schedule_faults();
  _half_diag_m = 0.5 * std::hypot(_config.robot_length_m, _config.robot_width_m);
  _prev_x_m = _config.initial.x_m;
  _prev_y_m = _config.initial.y_m;
  _prev_yaw_rad = _config.initial.yaw_rad;
  _colliding = _has_obstacles && w.collides(_config.initial.x_m, _config.initial.y_m, _config.initial.yaw_rad,
                                             _config.robot_length_m, _config.robot_width_m);
}

void Stepper::schedule_faults() {
  auto add = [this](double start_s, double end_s, const std::string& name, const std::string& detail) {
    if (!(start_s < _config.duration_s)) return;
    _scheduled.push_back(Scheduled{to_us(start_s), name + "_start", detail});
    if (end_s < _config.duration_s) _scheduled.push_back(Scheduled{to_us(end_s), name + "_end", detail});
  };
  for (const LinkWindow& b : _config.link.blackouts) add(b.start_s, b.end_s, "link_blackout", "");
  if (_config.link.byte_error_rate > 0.0) {
    std::ostringstream os;
    os << "byte_error_rate=" << _config.link.byte_error_rate;
    add(_config.link.byte_error_start_s, _config.link.byte_error_end_s, "link_corruption", os.str());
  }
  const SensorFaults& f = _config.sensor_faults;
  for (const FaultWindow& w : f.gyro_freeze) add(w.start_s, w.end_s, "gyro_freeze", "");
  for (const FaultWindow& w : f.gps_outage) add(w.start_s, w.end_s, "gps_outage", "");
  for (const GpsJumpWindow& w : f.gps_jump) {
    std::ostringstream os;
    os << "dx_m=" << w.dx_m << " dy_m=" << w.dy_m;
    add(w.start_s, w.end_s, "gps_jump", os.str());
  }
  static const char* const kSonarNames[] = {"left", "middle", "right"};
  for (const SonarDropoutWindow& w : f.sonar_dropout) {
    add(w.start_s, w.end_s, "sonar_dropout",
        std::string("sonar=") + (w.sonar >= 0 && w.sonar < 3 ? kSonarNames[w.sonar] : "all"));
  }
  std::stable_sort(_scheduled.begin(), _scheduled.end(),
                   [](const Scheduled& a, const Scheduled& b) { return a.t_us < b.t_us; });
}

void Stepper::emit(const char* kind, std::string detail) {
  _result.events.push_back(SimEvent{static_cast<double>(_t_us) * 1e-6, kind, std::move(detail)});
}

void Stepper::emit_scheduled() {
  while (_next_scheduled < _scheduled.size() && _scheduled[_next_scheduled].t_us <= _t_us) {
    const Scheduled& s = _scheduled[_next_scheduled++];
    _result.events.push_back(SimEvent{static_cast<double>(s.t_us) * 1e-6, s.kind, s.detail});
  }
}

bool Stepper::advance(double until_s) {
  if (_finished) return false;
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_s();
  const std::uint64_t until_us = std::min(to_us(until_s), _duration_us);
  while (!_finished && _t_us < until_us) {
    if (_t_us >= _next_board_us) {
      board_tick();
      _next_board_us += _board_us;
      if (_finished) break;
    }
    step_plant();
    _t_us += _dt_us;
    after_plant_step();
  }
  if (!_finished && _t_us >= _duration_us) finish("duration");
  _wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  _cpu_s += thread_cpu_s() - cpu0;
  _result.wall_time_s = _wall_s;
  _result.cpu_time_s = _cpu_s;
  const double sim_s = static_cast<double>(_t_us) * 1e-6;
  _result.real_time_factor = _wall_s > 0.0 ? sim_s / _wall_s : 0.0;
  return !_finished;
}

void Stepper::step_plant() {
  // The plant is a pure function of (state, commands, dt): once a step left the state unchanged
  // bit for bit (wheels held by stiction, braked), every further step with the same commands
  // would too, so it is skipped. Exact, and it makes the stiff at-rest sub-stepping free.
  if (_plant_resting && same_command(_cmd_left, _rest_left) && same_command(_cmd_right, _rest_right)) return;
  const PlantState before = _plant.state();
  _plant.step(_cmd_left, _cmd_right, static_cast<double>(_dt_us) * 1e-6);
  _plant_resting = std::memcmp(&before, &_plant.state(), sizeof before) == 0;
  _rest_left = _cmd_left;
  _rest_right = _cmd_right;
}

void Stepper::after_plant_step() {
  if (!_has_obstacles) return;
  const PlantState& s = _plant.state();
  // No point of the footprint moves farther than the CG displacement plus the turn times the half
  // diagonal; while that sum stays below the last clearance, no contact is possible and the
  // overlap test is skipped (the outcome is the same as testing every step).
  _clear_budget_m -=
      std::hypot(s.x_m - _prev_x_m, s.y_m - _prev_y_m) + std::fabs(s.yaw_rad - _prev_yaw_rad) * _half_diag_m;
  _prev_x_m = s.x_m;
  _prev_y_m = s.y_m;
  _prev_yaw_rad = s.yaw_rad;
  if (_clear_budget_m > 0.0) return;
  const World& w = _config.world;
  const double length = _config.robot_length_m, width = _config.robot_width_m;
  // One pass over the obstacles: any overlap makes the clearance 0, so the overlap test is only
  // needed to tell a contact from a footprint that merely touches (clearance exactly 0).
  const double clearance = w.clearance_m(s.x_m, s.y_m, s.yaw_rad, length, width);
  const bool hit = !(clearance > 0.0) && w.collides(s.x_m, s.y_m, s.yaw_rad, length, width);
  _clear_budget_m = hit ? 0.0 : clearance - 1e-9;
  if (hit && !_colliding) {
    ++_result.counters.collisions;
    if (!_result.collided) {
      _result.collided = true;
      _result.collision_time_s = static_cast<double>(_t_us) * 1e-6;
    }
    emit("collision", fmt_xy(s.x_m, s.y_m));
    if (_config.stop_on_collision) {
      _colliding = hit;
      finish("collision");
      return;
    }
  }
  _colliding = hit;
}

void Stepper::board_tick() {
  emit_scheduled();
  const std::uint32_t now32 = static_cast<std::uint32_t>(_t_us);  // micros() wraps like the board's
  const PlantState& s = _plant.state();

  // ---- sensor board ----
  const rover::app::SensorOutputs& prev = _sensor_board.outputs();
  _suite.sample(_t_us, s, s.omega_left_rad_s, s.omega_right_rad_s, prev.fire_sonar,
                static_cast<int>(prev.sonar_to_fire), &_sensor_in);
  bool status_corrupted = false;
  LinkFrame frame;
  if (_to_sensor.receive(_t_us, &frame)) {
    std::copy(frame.bytes, frame.bytes + frame.size, _status_buf);
    _sensor_in.status_bytes = _status_buf;
    _sensor_in.status_size = frame.size;
    status_corrupted = frame.corrupted;
  }
  const rover::app::SensorOutputs& so = _sensor_board.tick(now32, _sensor_in);
  if (status_corrupted && so.status_fresh) {
    ++_result.counters.corrupted_accepted;
    emit("corrupted_accepted", "status frame (sensor board)");
  }
  if (so.sensor_frame_fresh) _to_motor.send(_t_us, so.sensor_frame, so.sensor_frame_size);
  if (so.gps_frame_fresh) _to_motor.send(_t_us, so.gps_frame, so.gps_frame_size);
  if (so.log_fresh && _config.record_log) _result.log_lines.emplace_back(so.log_line, so.log_size);

  // ---- motor board ----
  _motor_in.clear();
  std::uint32_t corrupted_in = 0;
  while (_motor_in.frame_count < rover::app::MotorInputs::kMaxFrames && _to_motor.receive(_t_us, &frame)) {
    _motor_in.add_frame(frame.bytes, frame.size);
    corrupted_in += frame.corrupted ? 1u : 0u;
  }
  const std::uint32_t rejected_before = _motor_board.link().counters().rejected();
  const rover::app::MotorOutputs& mo = _motor_board.tick(now32, _motor_in);
  if (corrupted_in > 0) {
    // Intact frames are never rejected, so a corrupted frame not rejected was accepted.
    const std::uint32_t rejected = _motor_board.link().counters().rejected() - rejected_before;
    if (corrupted_in > rejected) {
      _result.counters.corrupted_accepted += corrupted_in - rejected;
      emit("corrupted_accepted", "sensor/gps frame (motor board)");
    }
  }
  if (mo.status_fresh) _to_sensor.send(_t_us, mo.status_frame, mo.status_frame_size);
  _cmd_left = side_command(mo.left);
  _cmd_right = side_command(mo.right);

  // ---- events and end conditions ----
  const rover::app::MotorEvents& ev = mo.events;
  if (ev.failsafe_entered) {
    ++_result.counters.failsafe_events;
    emit("failsafe_entered");
  }
  if (ev.failsafe_left) emit("failsafe_left");
  if (ev.escape_started) {
    ++_result.counters.escapes;
    emit("escape_started");
  }
  if (ev.line_lost) {
    ++_result.counters.line_lost_events;
    emit("line_lost");
  }
  if (!_line_mode) {
    bool newly = false;
    if (ev.target_reached) {
      emit("target_reached");
      newly = true;
    }
    const double dx = s.x_m - _target_x, dy = s.y_m - _target_y;
    if (dx * dx + dy * dy <= _tol2 && !_result.reached) {
      emit("truth_reached", fmt_xy(s.x_m, s.y_m));
      newly = true;
    }
    if (newly && !_result.reached) {
      _result.reached = true;
      _result.reached_time_s = static_cast<double>(_t_us) * 1e-6;
      _stop_at_us = _t_us + to_us(_config.stop_after_reached_s);
    }
  } else if (!_line_done && _motor_board.started()) {
    const guidance::LineState st = _motor_board.line_follower().state();
    if (st == guidance::LineState::kEnd || st == guidance::LineState::kLost) {
      _line_done = true;
      _result.line_result = st == guidance::LineState::kEnd ? "end" : "lost";
      if (st == guidance::LineState::kEnd) emit("line_end");
      _stop_at_us = _t_us + to_us(_config.stop_after_reached_s);
    }
  }

  if (_t_us >= _next_record_us) {
    record();
    _next_record_us += _record_us;
  }
  if (_t_us >= _stop_at_us) {
    finish(_line_mode ? (_result.line_result == "end" ? "line_end" : "line_lost") : "reached");
  }
}

void Stepper::record() {
  _last_record_us = _t_us;
  SimResult& r = _result;
  const PlantState& s = _plant.state();
  r.t_s.push_back(static_cast<double>(_t_us) * 1e-6);
  r.x_m.push_back(s.x_m);
  r.y_m.push_back(s.y_m);
  r.yaw_rad.push_back(wrap(s.yaw_rad));
  r.v_left_m_s.push_back(s.omega_left_rad_s * _wheel_radius_m);
  r.v_right_m_s.push_back(s.omega_right_rad_s * _wheel_radius_m);
  const estimation::Pose p = _motor_board.pose();
  r.est_x_m.push_back(static_cast<double>(p.x_m) + r.est_offset_x_m);
  r.est_y_m.push_back(static_cast<double>(p.y_m) + r.est_offset_y_m);
  r.est_yaw_rad.push_back(static_cast<double>(p.yaw_rad));
  const rover::app::MotorOutputs& mo = _motor_board.outputs();
  r.pwm_left.push_back(mo.left.pwm);
  r.pwm_right.push_back(mo.right.pwm);
  r.dir_left.push_back(static_cast<std::uint8_t>(mo.left.direction));
  r.dir_right.push_back(static_cast<std::uint8_t>(mo.right.direction));
  r.failsafe.push_back(mo.failsafe ? 1u : 0u);
  r.line_bits.push_back(_sensor_board.line().state().code());
  r.guidance_state.push_back(_motor_board.guidance_state());
  const World& w = _config.world;
  r.clearance_m.push_back(_has_obstacles ? w.clearance_m(s.x_m, s.y_m, s.yaw_rad, _config.robot_length_m,
                                                         _config.robot_width_m)
                                         : std::numeric_limits<double>::infinity());
  if (_has_tape) {
    // Cross-track at the IR bar (what the follower steers), not at the CG, which cuts corners.
    const double f = _config.noise.ir_forward_m;
    double progress = 0.0;
    r.tape_distance_m.push_back(
        w.tape_distance_m(s.x_m + f * std::cos(s.yaw_rad), s.y_m + f * std::sin(s.yaw_rad), &progress));
    r.tape_progress.push_back(progress);
  } else {
    r.tape_distance_m.push_back(std::numeric_limits<double>::infinity());
    r.tape_progress.push_back(0.0);
  }
  r.target_distance_m.push_back(_line_mode ? kNaN : std::hypot(s.x_m - _target_x, s.y_m - _target_y));
  r.gyro_rate_rad_s.push_back(static_cast<double>(_sensor_board.gyro().rate_rad_s()));
  r.fused_yaw_rad.push_back(static_cast<double>(_sensor_board.heading().yaw_rad()));
  const sensing::SonarReading sl = _sensor_board.sonar(sensing::SonarId::kLeft);
  const sensing::SonarReading sm = _sensor_board.sonar(sensing::SonarId::kMiddle);
  const sensing::SonarReading sr = _sensor_board.sonar(sensing::SonarId::kRight);
  auto range = [](const sensing::SonarReading& v) {
    return v.status == sensing::SonarStatus::kOk ? static_cast<double>(v.range_m) : kNaN;
  };
  r.sonar_left_m.push_back(range(sl));
  r.sonar_middle_m.push_back(range(sm));
  r.sonar_right_m.push_back(range(sr));
}

void Stepper::finish(const char* reason) {
  if (_finished) return;
  _finished = true;
  if (_last_record_us != _t_us) record();  // the final state is always in the arrays
  SimResult& r = _result;
  r.end_time_s = static_cast<double>(_t_us) * 1e-6;
  r.end_reason = reason;
  SimCounters& c = r.counters;
  const link::LinkCounters& mc = _motor_board.link().counters();
  c.frames_rejected = mc.rejected();
  c.rejected_bad_length = mc.bad_length;
  c.rejected_bad_crc = mc.bad_crc;
  c.rejected_bad_version = mc.bad_version;
  c.rejected_bad_type = mc.bad_type;
  c.rejected_bad_value = mc.bad_value;
  c.frames_accepted = mc.ok;
  c.status_rejected = _sensor_board.status_link().counters().rejected();
  c.control_steps = _motor_board.control_steps();
  c.log_rows = _sensor_board.log_rows();
  r.link_to_motor = _to_motor.stats();
  r.link_to_sensor = _to_sensor.stats();
  c.frames_sent = r.link_to_motor.sent + r.link_to_sensor.sent;
  c.frames_lost = r.link_to_motor.dropped() + r.link_to_sensor.dropped();
  c.frames_corrupted = r.link_to_motor.corrupted + r.link_to_sensor.corrupted;
}

SimResult run(const SimConfig& config) {
  Stepper stepper(config);
  stepper.run_to_end();
  return stepper.take_result();
}

}  // namespace sim
}  // namespace rover
