// SPDX-License-Identifier: MIT
// Bindings of firmware/core sensing (encoder speed, sonar, IR line sensors, gyro, compass) as
// megarover._core.sensing. Translation only; the NMEA parser and geodetic conversion are bound by
// register_nmea into the same submodule. Enum values drop the C++ `k` and are snake_case, as in
// the plant bindings (kTooClose -> too_close, k250Dps -> dps_250). World points are returned as
// (x_m, y_m) tuples.
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include <string>
#include <tuple>

#include "helpers.h"
#include "register.h"
#include "rover/sensing/compass.h"
#include "rover/sensing/encoder_speed.h"
#include "rover/sensing/gyro.h"
#include "rover/sensing/line_sensors.h"
#include "rover/sensing/sonar.h"

namespace nb = nanobind;
using megarover_bindings::Repr;
using namespace rover::sensing;

namespace {

// One field list per struct drives its attributes and __repr__ (helpers.h).
#define ROVER_ENCODER_SPEED_PARAMS(X, T) \
  X(T, slots) X(T, edges_per_slot) X(T, wheel_radius_m) X(T, debounce_us) X(T, window_us) X(T, timeout_us) \
  X(T, whole_slots) X(T, seed_window_us) X(T, variant)
#define ROVER_SONAR_PARAMS(X, T) X(T, speed_of_sound_m_s) X(T, min_range_m) X(T, max_range_m) X(T, timeout_us)
#define ROVER_SONAR_READING(X, T) X(T, range_m) X(T, status)
#define ROVER_SONAR_MOUNT(X, T) X(T, x_m) X(T, y_m) X(T, yaw_rad)
#define ROVER_LINE_STATE(X, T) X(T, left) X(T, middle) X(T, right)
#define ROVER_LINE_SENSORS_PARAMS(X, T) X(T, active_low) X(T, filter_samples)
#define ROVER_GYRO_PARAMS(X, T) X(T, range) X(T, z_sign) X(T, bias_rad_s) X(T, freeze_samples)
#define ROVER_GYRO_BIAS_CALIBRATOR_PARAMS(X, T) X(T, samples) X(T, max_spread_rad_s)
#define ROVER_COMPASS_PARAMS(X, T)                                                                          \
  X(T, forward_axis) X(T, left_axis) X(T, up_axis) X(T, lsb_per_ut) X(T, hard_iron_forward_lsb)             \
  X(T, hard_iron_left_lsb) X(T, hard_iron_up_lsb) X(T, soft_iron_ff) X(T, soft_iron_fl) X(T, soft_iron_lf) \
  X(T, soft_iron_ll) X(T, declination_rad) X(T, expected_field_ut) X(T, field_tolerance) X(T, overflow_raw)
#define ROVER_COMPASS_READING(X, T)                                                                       \
  X(T, forward_ut) X(T, left_ut) X(T, up_ut) X(T, horizontal_ut) X(T, heading_rad) X(T, yaw_rad) X(T, valid) \
  X(T, disturbed)

void bind_encoder_speed(nb::module_& s) {
  nb::enum_<EncoderSpeedVariant>(s, "EncoderSpeedVariant")
      .value("seed", EncoderSpeedVariant::kSeed)
      .value("period", EncoderSpeedVariant::kPeriod);
  ROVER_BIND_STRUCT(s, EncoderSpeedParams, ROVER_ENCODER_SPEED_PARAMS);
  s.def("distance_per_edge_m", &distance_per_edge_m, nb::arg("params"),
        "Tread travel per counted edge, 2 pi r / (slots * edges_per_slot) [m].");

  nb::class_<EncoderSpeed>(s, "EncoderSpeed", "One wheel's speed estimator and odometer (edge times in us).")
      .def(nb::init<const EncoderSpeedParams&>(), nb::arg("params") = EncoderSpeedParams())
      .def_ro_static("HISTORY", &EncoderSpeed::kHistory)
      .def("set_direction", &EncoderSpeed::set_direction, nb::arg("direction"))
      .def("add_edge", &EncoderSpeed::add_edge, nb::arg("t_us"))
      .def("update", &EncoderSpeed::update, nb::arg("now_us"))
      .def("speed_m_s", &EncoderSpeed::speed_m_s)
      .def("distance_m", &EncoderSpeed::distance_m)
      .def("ticks", &EncoderSpeed::ticks)
      .def("accepted_edges", &EncoderSpeed::accepted_edges)
      .def("rejected_edges", &EncoderSpeed::rejected_edges)
      .def("last_edge_us", &EncoderSpeed::last_edge_us)
      .def("direction", &EncoderSpeed::direction)
      .def("distance_per_edge", &EncoderSpeed::distance_per_edge)
      .def("params", &EncoderSpeed::params, nb::rv_policy::copy)
      .def("reset", &EncoderSpeed::reset);
}

void bind_sonar(nb::module_& s) {
  nb::enum_<SonarStatus>(s, "SonarStatus")
      .value("ok", SonarStatus::kOk)
      .value("no_echo", SonarStatus::kNoEcho)
      .value("too_close", SonarStatus::kTooClose)
      .value("too_far", SonarStatus::kTooFar)
      .value("timeout", SonarStatus::kTimeout);
  nb::enum_<SonarId>(s, "SonarId")
      .value("left", SonarId::kLeft)
      .value("middle", SonarId::kMiddle)
      .value("right", SonarId::kRight);
  s.attr("SONAR_COUNT") = kSonarCount;

  ROVER_BIND_STRUCT(s, SonarParams, ROVER_SONAR_PARAMS);
  ROVER_BIND_STRUCT(s, SonarReading, ROVER_SONAR_READING).def("valid", &SonarReading::valid);
  ROVER_BIND_STRUCT(s, SonarMount, ROVER_SONAR_MOUNT);
  nb::class_<SonarGeometry>(s, "SonarGeometry")
      .def(nb::init<>())
      .def_rw("left", &SonarGeometry::left)
      .def_rw("middle", &SonarGeometry::middle)
      .def_rw("right", &SonarGeometry::right)
      .def("mount", &SonarGeometry::mount, nb::arg("id"), nb::rv_policy::copy)
      .def("__repr__", [](const SonarGeometry& g) {
        auto mount = [](const SonarMount& m) {
          return Repr("SonarMount").field("x_m", m.x_m).field("y_m", m.y_m).field("yaw_rad", m.yaw_rad).str();
        };
        return "SonarGeometry(left=" + mount(g.left) + ", middle=" + mount(g.middle) + ", right=" + mount(g.right) +
               ")";
      });

  s.def("seed_sonar_params", &seed_sonar_params, "The seed's conversion: 340 m/s, no limits, no timeout.");
  s.def("speed_of_sound_m_s", &speed_of_sound_m_s, nb::arg("temp_c"));
  s.def("sonar_reading", &sonar_reading, nb::arg("echo_us"), nb::arg("params") = SonarParams());
  s.def("sonar_echo_us", &sonar_echo_us, nb::arg("range_m"), nb::arg("params") = SonarParams());
  s.def(
      "sonar_world_point",
      [](const SonarMount& mount, float x_m, float y_m, float yaw_rad, float range_m) {
        const rover::math::Vec2 q = sonar_world_point(mount, x_m, y_m, yaw_rad, range_m);
        return std::make_tuple(q.x, q.y);
      },
      nb::arg("mount"), nb::arg("x_m"), nb::arg("y_m"), nb::arg("yaw_rad"), nb::arg("range_m"),
      "World (ENU) point (x_m, y_m) of an echo at range_m from a sonar at `mount` on a robot at (x_m, y_m, yaw_rad).");
  s.def(
      "sonar_world_point",
      [](const SonarGeometry& geometry, SonarId id, float x_m, float y_m, float yaw_rad, float range_m) {
        const rover::math::Vec2 q = sonar_world_point(geometry, id, x_m, y_m, yaw_rad, range_m);
        return std::make_tuple(q.x, q.y);
      },
      nb::arg("geometry"), nb::arg("id"), nb::arg("x_m"), nb::arg("y_m"), nb::arg("yaw_rad"), nb::arg("range_m"));
}

void bind_line_sensors(nb::module_& s) {
  ROVER_BIND_STRUCT(s, LineState, ROVER_LINE_STATE)
      .def("code", &LineState::code)
      .def_static("from_code", &LineState::from_code, nb::arg("code"))
      .def("none", &LineState::none)
      .def("__eq__", [](const LineState& a, const LineState& b) { return a == b; })
      .def("__hash__", [](const LineState& a) { return a.code(); });
  s.def("line_code", &line_code, nb::arg("left"), nb::arg("middle"), nb::arg("right"),
        "Pack three flags into the L<<2 | M<<1 | R code.");
  ROVER_BIND_STRUCT(s, LineSensorsParams, ROVER_LINE_SENSORS_PARAMS);
  nb::class_<LineSensors>(s, "LineSensors", "Raw IR pin levels (True = HIGH) -> filtered line state.")
      .def(nb::init<const LineSensorsParams&>(), nb::arg("params") = LineSensorsParams())
      .def_ro_static("MAX_FILTER_SAMPLES", &LineSensors::kMaxFilterSamples)
      .def("update", &LineSensors::update, nb::arg("left_high"), nb::arg("middle_high"), nb::arg("right_high"))
      .def("state", &LineSensors::state)
      .def("raw_state", &LineSensors::raw_state)
      .def("params", &LineSensors::params, nb::rv_policy::copy)
      .def("reset", &LineSensors::reset);
}

void bind_gyro(nb::module_& s) {
  nb::enum_<GyroRange>(s, "GyroRange")
      .value("dps_250", GyroRange::k250Dps)
      .value("dps_500", GyroRange::k500Dps)
      .value("dps_1000", GyroRange::k1000Dps)
      .value("dps_2000", GyroRange::k2000Dps);
  s.def("gyro_lsb_per_dps", &gyro_lsb_per_dps, nb::arg("range"));
  s.def("gyro_rad_s_per_lsb", &gyro_rad_s_per_lsb, nb::arg("range"));
  ROVER_BIND_STRUCT(s, GyroParams, ROVER_GYRO_PARAMS);
  nb::class_<Gyro>(s, "Gyro", "MPU6050 raw z (LSB) -> yaw rate, CCW positive [rad/s].")
      .def(nb::init<const GyroParams&>(), nb::arg("params") = GyroParams())
      .def("update", &Gyro::update, nb::arg("raw_z"))
      .def("rate_rad_s", &Gyro::rate_rad_s)
      .def("saturated", &Gyro::saturated)
      .def("frozen", &Gyro::frozen)
      .def("set_bias_rad_s", &Gyro::set_bias_rad_s, nb::arg("bias_rad_s"))
      .def("bias_rad_s", &Gyro::bias_rad_s)
      .def("scale_rad_s_per_lsb", &Gyro::scale_rad_s_per_lsb)
      .def("params", &Gyro::params, nb::rv_policy::copy);
  ROVER_BIND_STRUCT(s, GyroBiasCalibratorParams, ROVER_GYRO_BIAS_CALIBRATOR_PARAMS);
  nb::class_<GyroBiasCalibrator>(s, "GyroBiasCalibrator", "At-rest gyro bias: mean of N still samples.")
      .def(nb::init<const GyroParams&, const GyroBiasCalibratorParams&>(), nb::arg("gyro") = GyroParams(),
           nb::arg("params") = GyroBiasCalibratorParams())
      .def("add", &GyroBiasCalibrator::add, nb::arg("raw_z"))
      .def("done", &GyroBiasCalibrator::done)
      .def("bias_rad_s", &GyroBiasCalibrator::bias_rad_s)
      .def("count", &GyroBiasCalibrator::count)
      .def("restarts", &GyroBiasCalibrator::restarts)
      .def("restart", &GyroBiasCalibrator::restart);
}

void bind_compass(nb::module_& s) {
  nb::enum_<MagAxis>(s, "MagAxis")
      .value("plus_x", MagAxis::kPlusX)
      .value("minus_x", MagAxis::kMinusX)
      .value("plus_y", MagAxis::kPlusY)
      .value("minus_y", MagAxis::kMinusY)
      .value("plus_z", MagAxis::kPlusZ)
      .value("minus_z", MagAxis::kMinusZ);
  ROVER_BIND_STRUCT(s, CompassParams, ROVER_COMPASS_PARAMS);
  ROVER_BIND_STRUCT(s, CompassReading, ROVER_COMPASS_READING);
  s.def("compass_heading_to_yaw_rad", &compass_heading_to_yaw_rad, nb::arg("heading_rad"),
        nb::arg("declination_rad"), "ENU yaw from a compass heading, wrap(pi/2 - psi_m - D) [rad].");
  s.def("yaw_to_compass_heading_rad", &yaw_to_compass_heading_rad, nb::arg("yaw_rad"), nb::arg("declination_rad"),
        "Compass heading in [0, 2 pi) for a yaw [rad].");
  s.def(
      "compass_robot_axes",
      [](const CompassParams& p, int16_t raw_x, int16_t raw_y, int16_t raw_z) {
        float f = 0.0f, l = 0.0f, u = 0.0f;
        compass_robot_axes(p, raw_x, raw_y, raw_z, &f, &l, &u);
        return std::make_tuple(f, l, u);
      },
      nb::arg("params"), nb::arg("raw_x"), nb::arg("raw_y"), nb::arg("raw_z"),
      "Raw sample in robot axes (forward, left, up) by the params' axis map, uncalibrated [LSB].");
  nb::class_<Compass>(s, "Compass", "Raw magnetometer -> calibrated heading and ENU yaw.")
      .def(nb::init<const CompassParams&>(), nb::arg("params") = CompassParams())
      .def("update", &Compass::update, nb::arg("raw_x"), nb::arg("raw_y"), nb::arg("raw_z"), nb::rv_policy::copy)
      .def("reading", &Compass::reading, nb::rv_policy::copy)
      .def("params", &Compass::params, nb::rv_policy::copy)
      .def("set_params", &Compass::set_params, nb::arg("params"));
  nb::class_<CompassCalibrator>(s, "CompassCalibrator", "Min/max hard- and soft-iron calibration during a turn.")
      .def(nb::init<const CompassParams&>(), nb::arg("params") = CompassParams())
      .def("add", &CompassCalibrator::add, nb::arg("raw_x"), nb::arg("raw_y"), nb::arg("raw_z"))
      .def("count", &CompassCalibrator::count)
      .def("ready", &CompassCalibrator::ready)
      .def("apply", &CompassCalibrator::apply, nb::arg("params"),
           "Write the calibration into `params` (modified in place); False when not ready.")
      .def("restart", &CompassCalibrator::restart);
}

}  // namespace

void register_sensing(nb::module_& m) {
  auto s = m.def_submodule("sensing", "Raw sensor readings -> SI (firmware/core/src/rover/sensing)");
  bind_encoder_speed(s);
  bind_sonar(s);
  bind_line_sensors(s);
  bind_gyro(s);
  bind_compass(s);
}
