// SPDX-License-Identifier: MIT
// Bindings of firmware/core app (the two boards' tick, their inputs/outputs, the mode config, its
// EEPROM image and serial command parser) as megarover._core.app. Translation only. Conventions as
// in the other bindings: enum values drop the C++ `k` and are snake_case; constants UPPER_CASE;
// byte buffers are `bytes`; decoders return (status, value or None); accessors that return module
// objects (encoder, heading fusion, observers, ...) return snapshot copies.
// C++ pointer + length inputs (GPS bytes, the status frame) become `bytes` arguments of tick(); the
// fixed arrays of SensorInputs (edges, echoes) become lists. Types of other areas (link frames,
// sensing/estimation/control/guidance params and modules) are the ones their own bindings register.
#include <nanobind/stl/array.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "helpers.h"
#include "register.h"
#include "rover/app/board_config.h"
#include "rover/app/motor_board.h"
#include "rover/app/sensor_board.h"

namespace nb = nanobind;
using megarover_bindings::bytes_ptr;
using namespace rover::app;
namespace rlink = rover::link;
namespace sensing = rover::sensing;

namespace {

#define ROVER_BOARD_CONFIG(X, T)                                                                              \
  X(T, mode) X(T, observer) X(T, guidance) X(T, speed) X(T, heading) X(T, estimator) X(T, control)            \
  X(T, environment) X(T, target_kind) X(T, target_x_m) X(T, target_y_m) X(T, target_lat_e7) X(T, target_lon_e7) \
  X(T, origin_lat_e7) X(T, origin_lon_e7)
#define ROVER_SENSOR_BOARD_PARAMS(X, T)                                                                      \
  X(T, encoder) X(T, gyro) X(T, compass) X(T, sonar) X(T, line) X(T, nmea) X(T, frame_period_us)             \
  X(T, log_period_us) X(T, sonar_period_us) X(T, sonar_stale_us) X(T, gyro_timeout_us) X(T, compass_timeout_us) \
  X(T, alpha) X(T, track_m) X(T, gyro_calibration)
#define ROVER_MOTOR_BOARD_PARAMS(X, T)                                                                       \
  X(T, failsafe_timeout_us) X(T, resume_frames) X(T, nominal_period_us) X(T, max_frame_gap_ms)               \
  X(T, max_odometry_speed_m_s) X(T, odometry_every_frames) X(T, encoder) X(T, sonars) X(T, gps_uere_m)       \
  X(T, min_gps_quality) X(T, max_gps_age_ms) X(T, lcd_period_us)
#define ROVER_MOTOR_SIDE(X, T) X(T, pwm) X(T, direction)
#define ROVER_MOTOR_EVENTS(X, T) \
  X(T, failsafe_entered) X(T, failsafe_left) X(T, escape_started) X(T, line_lost) X(T, target_reached)

nb::bytes to_bytes(const uint8_t* data, size_t size) { return nb::bytes(reinterpret_cast<const char*>(data), size); }

std::vector<uint32_t> edges(const uint32_t* values, uint8_t count) {
  return std::vector<uint32_t>(values, values + (count < SensorInputs::kMaxEdges ? count : SensorInputs::kMaxEdges));
}

void set_edges(const std::vector<uint32_t>& in, uint32_t* values, uint8_t* count) {
  if (in.size() > SensorInputs::kMaxEdges) throw nb::value_error("at most SensorInputs.MAX_EDGES edges per tick");
  for (size_t i = 0; i < in.size(); ++i) values[i] = in[i];
  *count = static_cast<uint8_t>(in.size());
}

template <typename T>
std::array<T, sensing::kSonarCount> get3(const T (&a)[sensing::kSonarCount]) {
  return {a[0], a[1], a[2]};
}

template <typename T>
void set3(T (&a)[sensing::kSonarCount], const std::array<T, sensing::kSonarCount>& v) {
  for (size_t i = 0; i < sensing::kSonarCount; ++i) a[i] = v[i];
}

void bind_config(nb::module_& s) {
  nb::enum_<Variant>(s, "Variant").value("seed", Variant::kSeed).value("default", Variant::kDefault);
  nb::enum_<GyroCalibration>(s, "GyroCalibration")
      .value("running", GyroCalibration::kRunning)
      .value("done", GyroCalibration::kDone)
      .value("abandoned", GyroCalibration::kAbandoned)
      .value("off", GyroCalibration::kOff);
  nb::enum_<TargetKind>(s, "TargetKind").value("relative", TargetKind::kRelative).value("gps", TargetKind::kGps);
  nb::enum_<Environment>(s, "Environment")
      .value("indoor", Environment::kIndoor)
      .value("outdoor", Environment::kOutdoor);
  nb::enum_<ConfigStatus>(s, "ConfigStatus")
      .value("ok", ConfigStatus::kOk)
      .value("bad_length", ConfigStatus::kBadLength)
      .value("bad_magic", ConfigStatus::kBadMagic)
      .value("bad_crc", ConfigStatus::kBadCrc)
      .value("bad_version", ConfigStatus::kBadVersion)
      .value("bad_value", ConfigStatus::kBadValue);
  nb::enum_<CommandResult>(s, "CommandResult")
      .value("ok", CommandResult::kOk)
      .value("empty", CommandResult::kEmpty)
      .value("unknown_command", CommandResult::kUnknownCommand)
      .value("bad_argument", CommandResult::kBadArgument)
      .value("missing_argument", CommandResult::kMissingArgument)
      .value("too_many_arguments", CommandResult::kTooManyArguments)
      .value("out_of_range", CommandResult::kOutOfRange);

  s.attr("CONFIG_VERSION") = kConfigVersion;
  s.attr("CONFIG_SIZE") = kConfigSize;
  s.attr("MAX_TARGET_M") = kMaxTargetM;

  ROVER_BIND_STRUCT(s, BoardConfig, ROVER_BOARD_CONFIG);
  s.def("config_valid", &config_valid, nb::arg("config"), "True when every field of the config is in range.");
  s.def("config_status_name", &config_status_name, nb::arg("status"));
  s.def(
      "encode_config",
      [](const BoardConfig& c) {
        uint8_t buf[kConfigSize];
        const size_t n = encode_config(c, buf, sizeof buf);
        if (n == 0) throw nb::value_error("config out of range (see config_valid)");
        return to_bytes(buf, n);
      },
      nb::arg("config"), "BoardConfig -> its 33-byte EEPROM image (magic, version, fields, CRC-8).");
  s.def(
      "decode_config",
      [](const nb::bytes& data) -> std::tuple<ConfigStatus, std::optional<BoardConfig>> {
        BoardConfig c;
        const ConfigStatus st = decode_config(bytes_ptr(data), data.size(), &c);
        if (st != ConfigStatus::kOk) return {st, std::nullopt};
        return {st, c};
      },
      nb::arg("data"), "EEPROM image -> (ConfigStatus, BoardConfig or None).");
  s.def("command_result_name", &command_result_name, nb::arg("result"));
  s.def(
      "apply_command",
      [](BoardConfig& c, const std::string& line) { return apply_command(line.data(), line.size(), &c); },
      nb::arg("config"), nb::arg("line"),
      "Parse one serial command line and apply it to config in place (changed only on CommandResult.ok).");
  s.def("mode_name", &mode_name, nb::arg("mode"));
  s.def("observer_name", &observer_name, nb::arg("observer"));
  s.def("variant_name", &variant_name, nb::arg("variant"));
  s.def("environment_name", &environment_name, nb::arg("environment"));
}

void bind_sensor_board(nb::module_& s) {
  s.attr("SENSOR_BOARD_RAM_BUDGET") = kSensorBoardRamBudget;
  ROVER_BIND_STRUCT(s, SensorBoardParams, ROVER_SENSOR_BOARD_PARAMS);

  nb::class_<SensorInputs>(s, "SensorInputs", "Raw readings since the previous SensorBoard.tick().")
      .def(nb::init<>())
      .def_ro_static("MAX_EDGES", &SensorInputs::kMaxEdges)
      .def_prop_rw(
          "edges_left_us", [](const SensorInputs& in) { return edges(in.edges_left_us, in.edges_left_count); },
          [](SensorInputs& in, const std::vector<uint32_t>& v) {
            set_edges(v, in.edges_left_us, &in.edges_left_count);
          },
          "New left encoder edge timestamps, oldest first [us] (at most MAX_EDGES).")
      .def_prop_rw(
          "edges_right_us", [](const SensorInputs& in) { return edges(in.edges_right_us, in.edges_right_count); },
          [](SensorInputs& in, const std::vector<uint32_t>& v) {
            set_edges(v, in.edges_right_us, &in.edges_right_count);
          },
          "New right encoder edge timestamps, oldest first [us] (at most MAX_EDGES).")
      .def("add_edge_left", &SensorInputs::add_edge_left, nb::arg("t_us"))
      .def("add_edge_right", &SensorInputs::add_edge_right, nb::arg("t_us"))
      .def_rw("direction_left", &SensorInputs::direction_left)
      .def_rw("direction_right", &SensorInputs::direction_right)
      .def_rw("gyro_z_raw", &SensorInputs::gyro_z_raw)
      .def_rw("gyro_fresh", &SensorInputs::gyro_fresh)
      .def_rw("mag_x_raw", &SensorInputs::mag_x_raw)
      .def_rw("mag_y_raw", &SensorInputs::mag_y_raw)
      .def_rw("mag_z_raw", &SensorInputs::mag_z_raw)
      .def_rw("compass_fresh", &SensorInputs::compass_fresh)
      .def_prop_rw(
          "echo_us", [](const SensorInputs& in) { return get3(in.echo_us); },
          [](SensorInputs& in, const std::array<uint32_t, sensing::kSonarCount>& v) { set3(in.echo_us, v); },
          "Echo pulse width per sonar (left, middle, right) [us].")
      .def_prop_rw(
          "echo_fresh", [](const SensorInputs& in) { return get3(in.echo_fresh); },
          [](SensorInputs& in, const std::array<bool, sensing::kSonarCount>& v) { set3(in.echo_fresh, v); },
          "Which sonars completed a measurement since the last tick (left, middle, right).")
      .def_rw("ir_left_high", &SensorInputs::ir_left_high)
      .def_rw("ir_middle_high", &SensorInputs::ir_middle_high)
      .def_rw("ir_right_high", &SensorInputs::ir_right_high)
      .def("clear", &SensorInputs::clear, "Back to 'nothing new' (keeps IR levels and direction overrides).");

  nb::class_<SensorOutputs>(s, "SensorOutputs", "What the sensor board's HAL does after a tick.")
      .def(nb::init<>())
      .def_prop_ro("sensor_frame", [](const SensorOutputs& o) { return to_bytes(o.sensor_frame, o.sensor_frame_size); })
      .def_ro("sensor_frame_fresh", &SensorOutputs::sensor_frame_fresh)
      .def_prop_ro("gps_frame", [](const SensorOutputs& o) { return to_bytes(o.gps_frame, o.gps_frame_size); })
      .def_ro("gps_frame_fresh", &SensorOutputs::gps_frame_fresh)
      .def_prop_ro("log_line", [](const SensorOutputs& o) { return std::string(o.log_line, o.log_size); })
      .def_ro("log_fresh", &SensorOutputs::log_fresh)
      .def_ro("fire_sonar", &SensorOutputs::fire_sonar)
      .def_ro("sonar_to_fire", &SensorOutputs::sonar_to_fire)
      .def_ro("status", &SensorOutputs::status)
      .def_ro("status_fresh", &SensorOutputs::status_fresh)
      .def_ro("status_result", &SensorOutputs::status_result);

  nb::class_<SensorBoard>(s, "SensorBoard", "Sensor board logic: tick(now_us, inputs) -> SensorOutputs.")
      .def(nb::init<const BoardConfig&, const SensorBoardParams&>(), nb::arg("config") = BoardConfig(),
           nb::arg("params") = SensorBoardParams())
      .def(
          "tick",
          [](SensorBoard& b, uint32_t now_us, const SensorInputs& inputs, const nb::bytes& gps,
             const nb::bytes& status) {
            if (gps.size() > 0xFFFFu) throw nb::value_error("at most 65535 GPS bytes per tick");
            if (status.size() > 0xFFu) throw nb::value_error("at most 255 status bytes per tick");
            SensorInputs in = inputs;
            in.gps_bytes = gps.size() > 0 ? bytes_ptr(gps) : nullptr;
            in.gps_size = static_cast<uint16_t>(gps.size());
            in.status_bytes = status.size() > 0 ? bytes_ptr(status) : nullptr;
            in.status_size = static_cast<uint8_t>(status.size());
            return b.tick(now_us, in);
          },
          nb::arg("now_us"), nb::arg("inputs"), nb::arg("gps") = nb::bytes("", 0), nb::arg("status") = nb::bytes("", 0),
          nb::rv_policy::copy,
          "One step at now_us [us] with the raw readings, the GPS UART bytes and the status frame read back.")
      .def("configure", &SensorBoard::configure, nb::arg("config"))
      .def("config", &SensorBoard::config, nb::rv_policy::copy)
      .def("params", &SensorBoard::params)
      .def("outputs", &SensorBoard::outputs, nb::rv_policy::copy)
      .def("clock_ms", &SensorBoard::clock_ms)
      .def("encoder_left", &SensorBoard::encoder_left, nb::rv_policy::copy)
      .def("encoder_right", &SensorBoard::encoder_right, nb::rv_policy::copy)
      .def("gyro", &SensorBoard::gyro, nb::rv_policy::copy)
      .def("compass", &SensorBoard::compass, nb::rv_policy::copy)
      .def("heading", &SensorBoard::heading, nb::rv_policy::copy)
      .def("gyro_calibration", &SensorBoard::gyro_calibration)
      .def("line", &SensorBoard::line, nb::rv_policy::copy)
      .def("gps", &SensorBoard::gps, nb::rv_policy::copy)
      .def("sonar", &SensorBoard::sonar, nb::arg("id"))
      .def("status_link", &SensorBoard::status_link, nb::rv_policy::copy)
      .def("frames_sent", &SensorBoard::frames_sent)
      .def("log_rows", &SensorBoard::log_rows);
}

void bind_motor_board(nb::module_& s) {
  s.attr("MOTOR_BOARD_RAM_BUDGET") = kMotorBoardRamBudget;
  s.attr("LCD_COLUMNS") = kLcdColumns;
  ROVER_BIND_STRUCT(s, MotorBoardParams, ROVER_MOTOR_BOARD_PARAMS);

  nb::class_<MotorInputs>(s, "MotorInputs", "Frames received since the previous MotorBoard.tick().")
      .def(nb::init<>())
      .def_ro_static("MAX_FRAMES", &MotorInputs::kMaxFrames)
      .def(
          "add_frame",
          [](MotorInputs& in, const nb::bytes& data) { return in.add_frame(bytes_ptr(data), data.size()); },
          nb::arg("data"), "Append one received frame; False when MAX_FRAMES are queued.")
      .def_prop_ro("frames",
                   [](const MotorInputs& in) {
                     std::vector<nb::bytes> out;
                     for (uint8_t i = 0; i < in.frame_count && i < MotorInputs::kMaxFrames; ++i) {
                       const uint16_t n = in.frames[i].size;
                       out.push_back(to_bytes(in.frames[i].bytes, n < rlink::kMaxFrameSize ? n : rlink::kMaxFrameSize));
                     }
                     return out;
                   })
      .def_ro("frame_count", &MotorInputs::frame_count)
      .def("clear", &MotorInputs::clear);

  ROVER_BIND_STRUCT(s, MotorSide, ROVER_MOTOR_SIDE);
  ROVER_BIND_STRUCT(s, MotorEvents, ROVER_MOTOR_EVENTS);

  nb::class_<MotorOutputs>(s, "MotorOutputs", "What the motor board's HAL does after a tick.")
      .def(nb::init<>())
      .def_ro("left", &MotorOutputs::left)
      .def_ro("right", &MotorOutputs::right)
      .def_prop_ro("status_frame", [](const MotorOutputs& o) { return to_bytes(o.status_frame, o.status_frame_size); })
      .def_ro("status_fresh", &MotorOutputs::status_fresh)
      .def_prop_ro("lcd_line1", [](const MotorOutputs& o) { return std::string(o.lcd_line1); })
      .def_prop_ro("lcd_line2", [](const MotorOutputs& o) { return std::string(o.lcd_line2); })
      .def_ro("lcd_fresh", &MotorOutputs::lcd_fresh)
      .def_ro("events", &MotorOutputs::events)
      .def_ro("failsafe", &MotorOutputs::failsafe)
      .def_ro("control_ran", &MotorOutputs::control_ran);

  s.def(
      "format_lcd",
      [](const rlink::StatusFrame& st, uint8_t line_code) {
        char l1[kLcdColumns + 1], l2[kLcdColumns + 1];
        format_lcd(st, line_code, l1, l2);
        return std::make_tuple(std::string(l1), std::string(l2));
      },
      nb::arg("status"), nb::arg("line_code") = 0, "The two 16-character LCD lines for a status frame.");
  s.def("guidance_state_name", &guidance_state_name, nb::arg("mode"), nb::arg("guidance_state"));

  nb::class_<MotorBoard>(s, "MotorBoard", "Motor board logic: tick(now_us, inputs) -> MotorOutputs, with failsafe.")
      .def(nb::init<const BoardConfig&, const MotorBoardParams&>(), nb::arg("config") = BoardConfig(),
           nb::arg("params") = MotorBoardParams())
      .def("tick", &MotorBoard::tick, nb::arg("now_us"), nb::arg("inputs"), nb::rv_policy::copy,
           "One step at now_us [us] with the frames received since the last one.")
      .def("configure", &MotorBoard::configure, nb::arg("config"))
      .def(
          "command", [](MotorBoard& b, const std::string& line) { return b.command(line.data(), line.size()); },
          nb::arg("line"), "Parse and apply one serial command line; reconfigures on CommandResult.ok.")
      .def("config", &MotorBoard::config, nb::rv_policy::copy)
      .def("params", &MotorBoard::params, nb::rv_policy::copy)
      .def("outputs", &MotorBoard::outputs, nb::rv_policy::copy)
      .def("set_cascade_params", &MotorBoard::set_cascade_params, nb::arg("params"),
           "Override the controller gains (after configure(), which restores the variant's).")
      .def("set_field_params", &MotorBoard::set_field_params, nb::arg("params"))
      .def("set_line_params", &MotorBoard::set_line_params, nb::arg("params"))
      .def("started", &MotorBoard::started)
      .def("pose", &MotorBoard::pose)
      .def(
          "target_m",
          [](const MotorBoard& b) {
            const rover::math::Vec2 t = b.target_m();
            return std::make_tuple(t.x, t.y);
          },
          "Target (x_m, y_m) in the pose frame.")
      .def("failsafe", &MotorBoard::failsafe)
      .def("link", &MotorBoard::link, nb::rv_policy::copy)
      .def("control_steps", &MotorBoard::control_steps)
      .def("gps_fixes_used", &MotorBoard::gps_fixes_used)
      .def("last_sensor_frame", &MotorBoard::last_sensor_frame, nb::rv_policy::copy)
      .def("last_control", &MotorBoard::last_control, nb::rv_policy::copy)
      .def("odometer_m", &MotorBoard::odometer_m)
      .def("guidance_state", &MotorBoard::guidance_state)
      .def("cascade", &MotorBoard::cascade, nb::rv_policy::copy)
      .def("field", &MotorBoard::field, nb::rv_policy::copy)
      .def("line_follower", &MotorBoard::line_follower, nb::rv_policy::copy)
      .def("dead_reckoning", &MotorBoard::dead_reckoning, nb::rv_policy::copy)
      .def("kalman", &MotorBoard::kalman, nb::rv_policy::copy)
      .def("ekf", &MotorBoard::ekf, nb::rv_policy::copy)
      .def("locator", &MotorBoard::locator, nb::rv_policy::copy);
}

}  // namespace

void register_app(nb::module_& m) {
  auto s = m.def_submodule("app", "The two boards' tick(now_us, inputs) -> outputs and their mode config");
  bind_config(s);
  bind_sensor_board(s);
  bind_motor_board(s);
}
