// SPDX-License-Identifier: MIT
// Bindings of firmware/core control (PWM map, PID, wheel-speed allocation, the heading -> yaw rate
// -> wheel speed -> PWM cascade) as megarover._core.control. Translation only. Enum values drop the
// C++ `k` and are snake_case (kSeed -> seed, kYawRate -> yaw_rate), as in the other bindings.
// Nested parameter structs are fields (params.heading.kp = 2.0 edits in place).
#include <nanobind/stl/string.h>

#include <string>

#include "helpers.h"
#include "register.h"
#include "rover/control/allocation.h"
#include "rover/control/cascade.h"
#include "rover/control/pid.h"
#include "rover/control/pwm_map.h"

namespace nb = nanobind;
using namespace rover::control;

namespace {

// One field list per struct drives its attributes and __repr__ (helpers.h).
#define ROVER_PWM_MAP_PARAMS(X, T) X(T, dead_band_pwm) X(T, c4) X(T, c3) X(T, c2) X(T, c1) X(T, c0)
#define ROVER_PID_PARAMS(X, T)                                                                               \
  X(T, kp) X(T, ki) X(T, kd) X(T, out_min) X(T, out_max) X(T, integral_min) X(T, integral_max)              \
  X(T, derivative_filter_s) X(T, anti_windup) X(T, derivative_on_error)
#define ROVER_ALLOCATION_PARAMS(X, T) \
  X(T, variant) X(T, wheel_radius_m) X(T, track_m) X(T, alpha) X(T, wheel_speed_max_rad_s)
#define ROVER_WHEEL_SPEEDS(X, T) X(T, left_rad_s) X(T, right_rad_s) X(T, speed_m_s) X(T, yaw_rate_rad_s) X(T, limited)
#define ROVER_CASCADE_PARAMS(X, T)                                                                           \
  X(T, allocation) X(T, heading) X(T, wheel) X(T, pwm_map) X(T, k_omega_rad_s_v) X(T, motor_damping_nm_s_rad) \
  X(T, motors_per_side) X(T, rolling_resistance_n) X(T, feedforward) X(T, stop_wheel_speed_rad_s)
#define ROVER_CASCADE_SETPOINT(X, T) X(T, mode) X(T, speed_m_s) X(T, heading_rad) X(T, yaw_rate_rad_s)
#define ROVER_CASCADE_MEASUREMENT(X, T) \
  X(T, yaw_rad) X(T, yaw_rate_rad_s) X(T, wheel_left_rad_s) X(T, wheel_right_rad_s)
#define ROVER_SIDE_COMMAND(X, T) X(T, pwm) X(T, direction) X(T, command_pwm) X(T, feedforward_pwm)
#define ROVER_CASCADE_OUTPUT(X, T) X(T, left) X(T, right) X(T, yaw_rate_cmd_rad_s) X(T, heading_error_rad) X(T, wheels)

void bind_pwm_map(nb::module_& c) {
  ROVER_BIND_STRUCT(c, PwmMapParams, ROVER_PWM_MAP_PARAMS);
  nb::class_<PwmMap>(c, "PwmMap", "Shield PWM (0..255) <-> average motor voltage, with the tabulated inverse.")
      .def(nb::init<const PwmMapParams&>(), nb::arg("params") = PwmMapParams())
      .def_ro_static("TABLE_SIZE", &PwmMap::kTableSize)
      .def_ro_static("PWM_MAX", &PwmMap::kPwmMax)
      .def("voltage", &PwmMap::voltage, nb::arg("pwm"), "Average voltage for a PWM command [V].")
      .def("min_voltage", &PwmMap::min_voltage)
      .def("max_voltage", &PwmMap::max_voltage)
      .def("pwm_for_voltage", &PwmMap::pwm_for_voltage, nb::arg("v"), "PWM giving voltage v (0 in the dead band).")
      .def("params", &PwmMap::params, nb::rv_policy::copy);
}

void bind_pid(nb::module_& c) {
  ROVER_BIND_STRUCT(c, PidParams, ROVER_PID_PARAMS);
  nb::class_<Pid>(c, "Pid", "PID: derivative on measurement, output clamps, conditional-integration anti-windup.")
      .def(nb::init<const PidParams&>(), nb::arg("params") = PidParams())
      .def("update", &Pid::update, nb::arg("setpoint"), nb::arg("measurement"), nb::arg("dt_s"),
           nb::arg("feedforward") = 0.0f)
      .def("update_with_rate", &Pid::update_with_rate, nb::arg("setpoint"), nb::arg("measurement"),
           nb::arg("measurement_rate"), nb::arg("dt_s"), nb::arg("feedforward") = 0.0f)
      .def("update_error", &Pid::update_error, nb::arg("error"), nb::arg("measurement_rate"), nb::arg("dt_s"),
           nb::arg("feedforward") = 0.0f)
      .def("reset", &Pid::reset)
      .def("set_integral", &Pid::set_integral, nb::arg("integral"))
      .def("integral", &Pid::integral)
      .def("last_output", &Pid::last_output)
      .def("saturated", &Pid::saturated)
      .def("params", &Pid::params, nb::rv_policy::copy)
      .def("set_params", &Pid::set_params, nb::arg("params"));
}

void bind_allocation(nb::module_& c) {
  nb::enum_<AllocationVariant>(c, "AllocationVariant")
      .value("seed", AllocationVariant::kSeed)
      .value("default", AllocationVariant::kDefault);
  ROVER_BIND_STRUCT(c, AllocationParams, ROVER_ALLOCATION_PARAMS);
  ROVER_BIND_STRUCT(c, WheelSpeeds, ROVER_WHEEL_SPEEDS);
  nb::class_<Allocator>(c, "Allocator", "Body (v, CCW yaw rate) -> wheel speeds with alpha; limit keeps the turn.")
      .def(nb::init<const AllocationParams&>(), nb::arg("params") = AllocationParams())
      .def("allocate", &Allocator::allocate, nb::arg("speed_m_s"), nb::arg("yaw_rate_rad_s"))
      .def("speed_m_s", &Allocator::speed_m_s, nb::arg("left_rad_s"), nb::arg("right_rad_s"))
      .def("yaw_rate_rad_s", &Allocator::yaw_rate_rad_s, nb::arg("left_rad_s"), nb::arg("right_rad_s"))
      .def("params", &Allocator::params, nb::rv_policy::copy)
      .def("set_params", &Allocator::set_params, nb::arg("params"));
}

void bind_cascade(nb::module_& c) {
  nb::enum_<CascadeVariant>(c, "CascadeVariant")
      .value("seed", CascadeVariant::kSeed)
      .value("default", CascadeVariant::kDefault);
  nb::enum_<CascadeMode>(c, "CascadeMode")
      .value("stop", CascadeMode::kStop)
      .value("heading", CascadeMode::kHeading)
      .value("yaw_rate", CascadeMode::kYawRate);
  nb::enum_<MotorDirection>(c, "MotorDirection")
      .value("backward", MotorDirection::kBackward)
      .value("brake", MotorDirection::kBrake)
      .value("forward", MotorDirection::kForward);

  c.def("heading_pid_params", &heading_pid_params, nb::arg("variant"), "Heading-loop gains of a variant.");
  c.def("wheel_pid_params", &wheel_pid_params, nb::arg("variant"), "Wheel-loop gains of a variant.");
  c.def("allocation_params", &allocation_params, nb::arg("variant"), "Allocation settings of a variant.");
  c.def("cascade_params", &cascade_params, nb::arg("variant"), "Full cascade parameter set of a variant.");

  ROVER_BIND_STRUCT(c, CascadeParams, ROVER_CASCADE_PARAMS);
  ROVER_BIND_STRUCT(c, CascadeSetpoint, ROVER_CASCADE_SETPOINT);
  ROVER_BIND_STRUCT(c, CascadeMeasurement, ROVER_CASCADE_MEASUREMENT);
  ROVER_BIND_STRUCT(c, SideCommand, ROVER_SIDE_COMMAND);
  ROVER_BIND_STRUCT(c, CascadeOutput, ROVER_CASCADE_OUTPUT);

  nb::class_<Cascade>(c, "Cascade", "Heading PID -> allocation -> wheel PI + feed-forward -> PWM and direction.")
      .def(nb::init<const CascadeParams&>(), nb::arg("params") = CascadeParams())
      .def("update", &Cascade::update, nb::arg("setpoint"), nb::arg("measurement"), nb::arg("dt_s"))
      .def("feedforward_pwm", &Cascade::feedforward_pwm, nb::arg("wheel_speed_rad_s"))
      .def("reset", &Cascade::reset)
      .def("params", &Cascade::params, nb::rv_policy::copy)
      .def("set_params", &Cascade::set_params, nb::arg("params"))
      .def("heading_pid", &Cascade::heading_pid, nb::rv_policy::copy)
      .def("left_pid", &Cascade::left_pid, nb::rv_policy::copy)
      .def("right_pid", &Cascade::right_pid, nb::rv_policy::copy);
}

}  // namespace

void register_control(nb::module_& m) {
  auto c = m.def_submodule("control", "firmware/core control: PWM map, PID, allocation, cascade (MODEL.md 4, 11)");
  bind_pwm_map(c);
  bind_pid(c);
  bind_allocation(c);
  bind_cascade(c);
}
