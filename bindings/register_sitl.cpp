// SPDX-License-Identifier: MIT
// Bindings of the SITL simulator (sim/link, sim/world, sim/sensors, sim/sitl) as megarover._core.sitl.
// Translation only. Structs: default constructor, keyword constructor for the small ones, read-write
// fields, __repr__. The std::vector members (world.boxes, sensor_faults.gyro_freeze, link.blackouts,
// ...) are bound list types (BoxList, ...) that are edited in place (append, slices) and accept any
// Python iterable on assignment. Results come back as a dict: numpy arrays per recorded channel,
// lists (events as (t_s, kind, detail) tuples, log_lines as str), ints and floats (see run()).
// Types of other areas are the ones their bindings register: PlantParams, PlantState, FrictionModel
// (sim), BoardConfig, SensorBoardParams, MotorBoardParams (app), SonarGeometry, GyroRange, MagAxis
// (sensing).
#include <nanobind/ndarray.h>
#include <nanobind/stl/bind_vector.h>
#include <nanobind/stl/function.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "helpers.h"
#include "register.h"
#include "sim/link/link_channel.h"
#include "sim/sensors/sensor_suite.h"
#include "sim/sitl/sim_config.h"
#include "sim/sitl/sim_result.h"
#include "sim/sitl/stepper.h"
#include "sim/world/world.h"

// The list members are bound types (edited in place), not converted copies.
NB_MAKE_OPAQUE(std::vector<rover::sim::LinkWindow>)
NB_MAKE_OPAQUE(std::vector<rover::sim::Box>)
NB_MAKE_OPAQUE(std::vector<rover::sim::Circle>)
NB_MAKE_OPAQUE(std::vector<rover::sim::Wall>)
NB_MAKE_OPAQUE(std::vector<rover::sim::TapePath>)
NB_MAKE_OPAQUE(std::vector<rover::sim::MagneticRegion>)
NB_MAKE_OPAQUE(std::vector<rover::sim::FaultWindow>)
NB_MAKE_OPAQUE(std::vector<rover::sim::GpsJumpWindow>)
NB_MAKE_OPAQUE(std::vector<rover::sim::SonarDropoutWindow>)

namespace nb = nanobind;
using megarover_bindings::to_numpy;
using namespace rover::sim;

namespace {

// One field list per struct drives its attributes, __repr__ and (small structs) the keyword __init__
// (helpers.h).
#define SITL_LINK_WINDOW(X, T) X(T, start_s) X(T, end_s)
#define SITL_LINK_PARAMS(X, T)                                                                                \
  X(T, latency_us) X(T, frame_loss_rate) X(T, byte_error_rate) X(T, byte_error_start_s) X(T, byte_error_end_s) \
  X(T, blackouts)
#define SITL_LINK_STATS(X, T) \
  X(T, sent) X(T, lost) X(T, blacked_out) X(T, overflowed) X(T, corrupted) X(T, bytes_corrupted) X(T, delivered)
#define SITL_BOX(X, T) X(T, cx) X(T, cy) X(T, sx) X(T, sy) X(T, yaw_rad)
#define SITL_CIRCLE(X, T) X(T, cx) X(T, cy) X(T, r)
#define SITL_WALL(X, T) X(T, x0) X(T, y0) X(T, x1) X(T, y1)
#define SITL_TAPE(X, T) X(T, points)
#define SITL_MAGNETIC(X, T) X(T, cx) X(T, cy) X(T, radius_m) X(T, deflection_rad) X(T, field_scale)
#define SITL_WORLD(X, T)                                                                                   \
  X(T, boxes) X(T, circles) X(T, walls) X(T, tape_width_m) X(T, tapes) X(T, magnetic) X(T, has_gps_origin) \
  X(T, origin_lat_deg) X(T, origin_lon_deg)
#define SITL_FAULT_WINDOW(X, T) X(T, start_s) X(T, end_s)
#define SITL_GPS_JUMP(X, T) X(T, start_s) X(T, end_s) X(T, dx_m) X(T, dy_m)
#define SITL_SONAR_DROPOUT(X, T) X(T, start_s) X(T, end_s) X(T, sonar)
#define SITL_SENSOR_FAULTS(X, T) X(T, gyro_freeze) X(T, gps_outage) X(T, gps_jump) X(T, sonar_dropout)
#define SITL_SENSOR_NOISE(X, T)                                                                               \
  X(T, encoder_slots) X(T, encoder_edges_per_slot) X(T, encoder_duty) X(T, encoder_jitter_us)                 \
  X(T, encoder_bounce_prob) X(T, encoder_bounce_max_us) X(T, encoder_time_resolution_us)                      \
  X(T, gyro_rate_hz) X(T, gyro_range) X(T, gyro_z_sign) X(T, gyro_bias_rad_s) X(T, gyro_bias_walk_rad_s_sqrt_s) \
  X(T, gyro_noise_rad_s) X(T, gyro_scale_error)                                                                 \
  X(T, compass_rate_hz) X(T, declination_rad) X(T, field_horizontal_ut) X(T, field_up_ut)                     \
  X(T, compass_lsb_per_ut) X(T, mag_forward_axis) X(T, mag_left_axis) X(T, mag_up_axis) X(T, mag_adc_min)     \
  X(T, mag_adc_max) X(T, mag_overflow_raw) X(T, hard_iron_forward_ut) X(T, hard_iron_left_ut)                 \
  X(T, hard_iron_up_ut) X(T, compass_noise_ut)                                                                  \
  X(T, sonar_geometry) X(T, speed_of_sound_m_s) X(T, sonar_cone_half_angle_rad) X(T, sonar_rays)              \
  X(T, sonar_min_range_m) X(T, sonar_max_range_m) X(T, sonar_range_noise_m) X(T, sonar_specular_incidence_rad) \
  X(T, sonar_specular_miss_prob) X(T, sonar_no_echo_us) X(T, sonar_max_pulse_us) X(T, sonar_rise_timeout_us)    \
  X(T, sonar_crosstalk_prob) X(T, sonar_trigger_delay_us)                                                       \
  X(T, ir_forward_m) X(T, ir_lateral_m) X(T, ir_footprint_radius_m) X(T, ir_threshold)                        \
  X(T, ir_ambient_walk_per_sqrt_s) X(T, ir_ambient_max) X(T, ir_rate_hz)                                       \
  X(T, gps_rate_hz) X(T, gps_baud) X(T, gps_latency_ms) X(T, gps_walk_sigma_m) X(T, gps_walk_tau_s)          \
  X(T, gps_white_sigma_m) X(T, gps_multipath_prob) X(T, gps_multipath_jump_m) X(T, gps_multipath_duration_s)   \
  X(T, gps_outage_sends_invalid) X(T, gps_speed_sigma_m_s) X(T, gps_satellites) X(T, gps_hdop)                 \
  X(T, gps_altitude_m) X(T, gps_geoid_m) X(T, gps_utc_start_s) X(T, gps_day) X(T, gps_month) X(T, gps_year)
#define SITL_SIM_CONFIG(X, T)                                                                                  \
  X(T, duration_s) X(T, physics_dt_s) X(T, board_period_s) X(T, seed) X(T, plant) X(T, friction) X(T, initial) \
  X(T, board) X(T, sensor_board) X(T, motor_board) X(T, world) X(T, noise) X(T, sensor_faults) X(T, link)     \
  X(T, record_period_s) X(T, record_log) X(T, robot_length_m) X(T, robot_width_m) X(T, target_tolerance_m)   \
  X(T, stop_on_collision) X(T, stop_after_reached_s)

nb::dict stats_dict(const LinkStats& s) {
  nb::dict d;
#define SITL_STAT(T, f) d[#f] = s.f;
  SITL_LINK_STATS(SITL_STAT, LinkStats)
#undef SITL_STAT
  d["dropped"] = s.dropped();
  return d;
}

/// The documented result dict (run.__doc__ lists the keys).
nb::dict result_dict(SimResult&& r) {
  nb::dict d;
#define SITL_ARRAY(name) d[#name] = to_numpy(std::move(r.name));
  SITL_ARRAY(t_s) SITL_ARRAY(x_m) SITL_ARRAY(y_m) SITL_ARRAY(yaw_rad) SITL_ARRAY(v_left_m_s) SITL_ARRAY(v_right_m_s)
  SITL_ARRAY(est_x_m) SITL_ARRAY(est_y_m) SITL_ARRAY(est_yaw_rad) SITL_ARRAY(pwm_left) SITL_ARRAY(pwm_right)
  SITL_ARRAY(dir_left) SITL_ARRAY(dir_right) SITL_ARRAY(failsafe) SITL_ARRAY(line_bits) SITL_ARRAY(guidance_state)
  SITL_ARRAY(clearance_m) SITL_ARRAY(tape_distance_m) SITL_ARRAY(tape_progress) SITL_ARRAY(target_distance_m)
  SITL_ARRAY(gyro_rate_rad_s) SITL_ARRAY(fused_yaw_rad) SITL_ARRAY(sonar_left_m) SITL_ARRAY(sonar_middle_m)
  SITL_ARRAY(sonar_right_m)
#undef SITL_ARRAY
  nb::list events;
  for (const SimEvent& e : r.events) events.append(nb::make_tuple(e.t_s, e.kind, e.detail));
  d["events"] = events;
  nb::list lines;
  for (const std::string& l : r.log_lines) lines.append(nb::str(l.data(), l.size()));
  d["log_lines"] = lines;
  const SimCounters& c = r.counters;
#define SITL_COUNTER(f) d[#f] = c.f;
  SITL_COUNTER(collisions) SITL_COUNTER(failsafe_events) SITL_COUNTER(escapes) SITL_COUNTER(line_lost_events)
  SITL_COUNTER(frames_sent) SITL_COUNTER(frames_lost) SITL_COUNTER(frames_corrupted) SITL_COUNTER(frames_rejected)
  SITL_COUNTER(frames_accepted) SITL_COUNTER(status_rejected) SITL_COUNTER(corrupted_accepted)
  SITL_COUNTER(control_steps) SITL_COUNTER(log_rows)
#undef SITL_COUNTER
  nb::dict reasons;
  reasons["bad_length"] = c.rejected_bad_length;
  reasons["bad_crc"] = c.rejected_bad_crc;
  reasons["bad_version"] = c.rejected_bad_version;
  reasons["bad_type"] = c.rejected_bad_type;
  reasons["bad_value"] = c.rejected_bad_value;
  d["frames_rejected_by_reason"] = reasons;
  d["link_to_motor"] = stats_dict(r.link_to_motor);
  d["link_to_sensor"] = stats_dict(r.link_to_sensor);
#define SITL_SCALAR(f) d[#f] = r.f;
  SITL_SCALAR(reached) SITL_SCALAR(reached_time_s) SITL_SCALAR(collided) SITL_SCALAR(collision_time_s)
  SITL_SCALAR(line_result) SITL_SCALAR(end_time_s) SITL_SCALAR(end_reason) SITL_SCALAR(target_x_m)
  SITL_SCALAR(target_y_m) SITL_SCALAR(est_offset_x_m) SITL_SCALAR(est_offset_y_m) SITL_SCALAR(wall_time_s)
  SITL_SCALAR(real_time_factor) SITL_SCALAR(cpu_time_s)
#undef SITL_SCALAR
  return d;
}

const char* const kRunDoc =
    "run(config, progress=None, progress_period_s=1.0) -> dict\n\n"
    "One closed-loop SITL run of the real boards. progress(t_s, duration_s) is called every\n"
    "progress_period_s of simulated time (the GIL is released in between). Keys:\n"
    "  arrays (numpy, one sample per record_period_s, final state last): t_s, x_m, y_m, yaw_rad,\n"
    "    v_left_m_s, v_right_m_s (truth), est_x_m, est_y_m, est_yaw_rad (motor board, world frame),\n"
    "    pwm_left, pwm_right, dir_left, dir_right (uint8; dir 0 release 1 forward 2 backward 3 brake),\n"
    "    failsafe, line_bits (L<<2|M<<1|R), guidance_state, clearance_m, tape_distance_m (at the IR bar),\n"
    "    tape_progress, target_distance_m, gyro_rate_rad_s, fused_yaw_rad, sonar_left_m,\n"
    "    sonar_middle_m, sonar_right_m (NaN unless ok)\n"
    "  events: list of (t_s, kind, detail); log_lines: the SD log (header first)\n"
    "  counters (int): collisions, failsafe_events, escapes, line_lost_events, frames_sent,\n"
    "    frames_lost, frames_corrupted, frames_rejected, frames_accepted, status_rejected,\n"
    "    corrupted_accepted, control_steps, log_rows; frames_rejected_by_reason (dict);\n"
    "    link_to_motor, link_to_sensor (dict of LinkStats fields + dropped)\n"
    "  outcome: reached, reached_time_s, collided, collision_time_s, line_result ('end'|'lost'|''),\n"
    "    end_time_s, end_reason ('duration'|'collision'|'reached'|'line_end'|'line_lost'),\n"
    "    target_x_m, target_y_m, est_offset_x_m, est_offset_y_m, wall_time_s, real_time_factor,\n"
    "    cpu_time_s (CPU time of the running thread)";

}  // namespace

void register_sitl(nb::module_& m) {
  auto s = m.def_submodule("sitl", "Software in the loop: link transport, world, sensor synthesis, stepper");

  // ---- link ----
  ROVER_BIND_VALUE_STRUCT(s, LinkWindow, SITL_LINK_WINDOW).def("contains", &LinkWindow::contains, nb::arg("t_s"));
  nb::bind_vector<std::vector<LinkWindow>>(s, "LinkWindowList");
  ROVER_BIND_STRUCT(s, LinkParams, SITL_LINK_PARAMS);
  {
    // Read-only counts, no constructor; dropped() comes before __repr__.
    auto cls = nb::class_<LinkStats>(s, "LinkStats") SITL_LINK_STATS(ROVER_DEF_RO, LinkStats);
    cls.def("dropped", &LinkStats::dropped);
    ROVER_DEF_REPR(cls, LinkStats, SITL_LINK_STATS);
  }
  s.def("validate_link", [](const LinkParams& p) { validate(p); }, nb::arg("params"),
        "Raise ValueError naming the first bad LinkParams field.");

  // ---- world ----
  ROVER_BIND_VALUE_STRUCT(s, Box, SITL_BOX);
  ROVER_BIND_VALUE_STRUCT(s, Circle, SITL_CIRCLE);
  ROVER_BIND_VALUE_STRUCT(s, Wall, SITL_WALL);
  ROVER_BIND_VALUE_STRUCT(s, TapePath, SITL_TAPE);
  ROVER_BIND_VALUE_STRUCT(s, MagneticRegion, SITL_MAGNETIC);
  nb::bind_vector<std::vector<Box>>(s, "BoxList");
  nb::bind_vector<std::vector<Circle>>(s, "CircleList");
  nb::bind_vector<std::vector<Wall>>(s, "WallList");
  nb::bind_vector<std::vector<TapePath>>(s, "TapePathList");
  nb::bind_vector<std::vector<MagneticRegion>>(s, "MagneticRegionList");
  ROVER_BIND_STRUCT(s, World, SITL_WORLD)
      .def(
          "raycast",
          [](const World& w, double x, double y, double angle_rad, double max_range_m) {
            double range = 0.0, incidence = 0.0;
            const bool hit = w.raycast(x, y, angle_rad, max_range_m, &range, &incidence);
            return std::make_tuple(hit, range, incidence);
          },
          nb::arg("x"), nb::arg("y"), nb::arg("angle_rad"), nb::arg("max_range_m"),
          "-> (hit, range_m, incidence_rad): nearest obstacle along the ray.")
      .def("on_tape", &World::on_tape, nb::arg("x"), nb::arg("y"))
      .def(
          "tape_distance_m",
          [](const World& w, double x, double y) {
            double progress = 0.0;
            const double d = w.tape_distance_m(x, y, &progress);
            return std::make_tuple(d, progress);
          },
          nb::arg("x"), nb::arg("y"), "-> (distance_m to the nearest tape centreline, progress 0..1 on the first)")
      .def("collides", &World::collides, nb::arg("x"), nb::arg("y"), nb::arg("yaw"), nb::arg("length_m"),
           nb::arg("width_m"))
      .def("clearance_m", &World::clearance_m, nb::arg("x"), nb::arg("y"), nb::arg("yaw"), nb::arg("length_m"),
           nb::arg("width_m"))
      .def("magnetic_deflection_rad", &World::magnetic_deflection_rad, nb::arg("x"), nb::arg("y"));

  // ---- sensors ----
  ROVER_BIND_STRUCT(s, SensorNoise, SITL_SENSOR_NOISE);
  ROVER_BIND_VALUE_STRUCT(s, FaultWindow, SITL_FAULT_WINDOW).def("contains", &FaultWindow::contains, nb::arg("t_s"));
  ROVER_BIND_VALUE_STRUCT(s, GpsJumpWindow, SITL_GPS_JUMP);
  ROVER_BIND_VALUE_STRUCT(s, SonarDropoutWindow, SITL_SONAR_DROPOUT);
  nb::bind_vector<std::vector<FaultWindow>>(s, "FaultWindowList");
  nb::bind_vector<std::vector<GpsJumpWindow>>(s, "GpsJumpWindowList");
  nb::bind_vector<std::vector<SonarDropoutWindow>>(s, "SonarDropoutWindowList");
  ROVER_BIND_STRUCT(s, SensorFaults, SITL_SENSOR_FAULTS);

  // ---- run ----
  ROVER_BIND_STRUCT(s, SimConfig, SITL_SIM_CONFIG);
  s.def("validate", [](const SimConfig& c) { validate(c); }, nb::arg("config"),
        "Raise ValueError naming the first bad SimConfig field.");
  s.def(
      "world_target_m",
      [](const SimConfig& c) {
        double x = 0.0, y = 0.0;
        world_target_m(c, &x, &y);
        return std::make_tuple(x, y);
      },
      nb::arg("config"), "-> (x_m, y_m): the target in the world frame, as the motor board places it.");
  s.def(
      "run",
      [](const SimConfig& c, std::function<void(double, double)> progress, double progress_period_s) {
        auto stepper = std::make_unique<Stepper>(c);
        if (!progress || !(progress_period_s > 0.0)) {
          nb::gil_scoped_release release;
          stepper->run_to_end();
        } else {
          double t = 0.0;
          bool running = true;
          while (running) {
            t += progress_period_s;
            {
              nb::gil_scoped_release release;
              running = stepper->advance(t);
            }
            progress(stepper->time_s(), c.duration_s);
          }
        }
        return result_dict(stepper->take_result());
      },
      nb::arg("config"), nb::arg("progress") = nb::none(), nb::arg("progress_period_s") = 1.0, kRunDoc);

  nb::class_<Stepper>(s, "Stepper", "Step-by-step run: advance(until_s) in chunks, then result().")
      .def(nb::init<const SimConfig&>(), nb::arg("config"))
      .def(
          "advance",
          [](Stepper& st, double until_s) {
            nb::gil_scoped_release release;
            return st.advance(until_s);
          },
          nb::arg("until_s"), "Run until simulated time until_s or the end; True while the run goes on.")
      .def_prop_ro("finished", &Stepper::finished)
      .def_prop_ro("time_s", &Stepper::time_s)
      .def_prop_ro("config", &Stepper::config, nb::rv_policy::copy)
      .def(
          "result", [](const Stepper& st) { return result_dict(SimResult(st.result())); },
          "The result so far (same keys as run(); complete once finished).");
}
