// SPDX-License-Identifier: MIT
// Bindings of firmware/core guidance (potential field with escape, line follower state machine) as
// megarover._core.guidance. Translation only. Enum values drop the C++ `k` and are snake_case
// (kSlightLeft -> slight_left), as in the other bindings; world points (math::Vec2) are (x_m, y_m)
// tuples; the C++ pointer + count of obstacle points is a Python list of ObstaclePoint.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "helpers.h"
#include "register.h"
#include "rover/guidance/line_follower.h"
#include "rover/guidance/potential_field.h"

namespace nb = nanobind;
using megarover_bindings::Repr;
using namespace rover::guidance;
using rover::math::Vec2;

namespace {

using XY = std::tuple<float, float>;

XY to_xy(const Vec2& v) { return std::make_tuple(v.x, v.y); }
Vec2 to_vec(const XY& t) { return Vec2(std::get<0>(t), std::get<1>(t)); }

// One field list per struct drives its attributes and __repr__ (helpers.h).
#define ROVER_POTENTIAL_FIELD_PARAMS(X, T)                                                                   \
  X(T, variant) X(T, attraction_gain_m_s) X(T, quadratic_radius_m) X(T, speed_max_m_s) X(T, reach_distance_m) \
  X(T, reach_release_m) X(T, repulsion_gain) X(T, influence_distance_m) X(T, unseen_influence_distance_m)     \
  X(T, seed_side_gain) X(T, seed_middle_gain) X(T, seed_local_min_speed_m_s) X(T, seed_escape_speed_m_s)      \
  X(T, seed_escape_gain) X(T, stagnation_force_ratio) X(T, stagnation_hold_s) X(T, progress_distance_m)       \
  X(T, progress_window_s) X(T, follow_distance_m) X(T, follow_corner_margin_m) X(T, follow_speed_m_s)          \
  X(T, follow_gain_rad_m) X(T, follow_range_m) X(T, leave_margin_m) X(T, corridor_half_width_m)               \
  X(T, corridor_length_m) X(T, escape_timeout_s) X(T, default_follow_side) X(T, memory_time_s)                \
  X(T, memory_max_range_m) X(T, memory_spacing_m) X(T, stop_clearance_m) X(T, slow_clearance_m)               \
  X(T, turn_slowdown)
#define ROVER_LINE_FOLLOWER_PARAMS(X, T)                                                                     \
  X(T, variant) X(T, speed_m_s) X(T, turn_speed_m_s) X(T, turn_rate_rad_s) X(T, pivot_rate_rad_s)             \
  X(T, reverse_speed_m_s) X(T, junction_advance_m) X(T, junction_tolerance_m) X(T, pivot_angle_rad)           \
  X(T, pivot_early_rad) X(T, lost_timeout_s) X(T, search_max_angle_rad) X(T, maneuver_timeout_s)              \
  X(T, default_side) X(T, fork_preference)
#define ROVER_LINE_INPUTS(X, T) X(T, line_bits) X(T, yaw_rad) X(T, odometer_m)
#define ROVER_LINE_COMMAND(X, T) \
  X(T, speed_m_s) X(T, yaw_rate_rad_s) X(T, stop) X(T, state) X(T, row) X(T, cross_flag) X(T, junction_flag)
#define ROVER_LINE_TRANSITION(X, T)                                                                          \
  X(T, from_mask) X(T, now_value) X(T, now_mask) X(T, prev_value) X(T, prev_mask) X(T, cond_value)            \
  X(T, cond_mask) X(T, next) X(T, default_side)

void bind_potential_field(nb::module_& g) {
  nb::enum_<FieldVariant>(g, "FieldVariant")
      .value("seed", FieldVariant::kSeed)
      .value("default", FieldVariant::kDefault);
  nb::enum_<FieldMode>(g, "FieldMode")
      .value("attract", FieldMode::kAttract)
      .value("escape", FieldMode::kEscape)
      .value("reached", FieldMode::kReached);
  g.def("field_mode_name", &field_mode_name, nb::arg("mode"));

  nb::class_<ObstaclePoint>(g, "ObstaclePoint", "A sonar echo in the world frame and the beam's body bearing.")
      .def(
          "__init__",
          [](ObstaclePoint* p, float x_m, float y_m, float bearing_rad) {
            new (p) ObstaclePoint();
            p->position_m = Vec2(x_m, y_m);
            p->bearing_rad = bearing_rad;
          },
          nb::arg("x_m") = 0.0f, nb::arg("y_m") = 0.0f, nb::arg("bearing_rad") = 0.0f)
      .def_prop_rw(
          "position_m", [](const ObstaclePoint& p) { return to_xy(p.position_m); },
          [](ObstaclePoint& p, const XY& xy) { p.position_m = to_vec(xy); }, "Echo point (x_m, y_m), world ENU.")
      .def_rw("bearing_rad", &ObstaclePoint::bearing_rad)
      .def("__repr__", [](const ObstaclePoint& v) {
        return Repr("ObstaclePoint").field("position_m", v.position_m).field("bearing_rad", v.bearing_rad).str();
      });

  ROVER_BIND_STRUCT(g, PotentialFieldParams, ROVER_POTENTIAL_FIELD_PARAMS);
  g.def("potential_field_params", &potential_field_params, nb::arg("variant"),
        "Parameter set of a variant (seed: Table 5 in SI).");

  nb::class_<FieldCommand>(g, "FieldCommand")
      .def(nb::init<>())
      .def_rw("speed_m_s", &FieldCommand::speed_m_s)
      .def_rw("heading_rad", &FieldCommand::heading_rad)
      .def_rw("mode", &FieldCommand::mode)
      .def_rw("escape_started", &FieldCommand::escape_started)
      .def_rw("escape_ended", &FieldCommand::escape_ended)
      .def_rw("reached", &FieldCommand::reached)
      .def_prop_rw(
          "force_m_s", [](const FieldCommand& c) { return to_xy(c.force_m_s); },
          [](FieldCommand& c, const XY& xy) { c.force_m_s = to_vec(xy); }, "Total field (fx, fy), world ENU [m/s].")
      .def_rw("distance_to_target_m", &FieldCommand::distance_to_target_m)
      .def_rw("follow_side", &FieldCommand::follow_side)
      .def("__repr__", [](const FieldCommand& v) {
        return Repr("FieldCommand")
            .field("speed_m_s", v.speed_m_s)
            .field("heading_rad", v.heading_rad)
            .field("mode", v.mode)
            .field("escape_started", v.escape_started)
            .field("escape_ended", v.escape_ended)
            .field("reached", v.reached)
            .field("force_m_s", v.force_m_s)
            .field("distance_to_target_m", v.distance_to_target_m)
            .field("follow_side", v.follow_side)
            .str();
      });

  nb::class_<PotentialField>(g, "PotentialField", "Potential-field guidance with boundary-following escape.")
      .def(nb::init<const PotentialFieldParams&>(), nb::arg("params") = PotentialFieldParams())
      .def_ro_static("MAX_POINTS", &PotentialField::kMaxPoints)
      .def_ro_static("MEMORY_SIZE", &PotentialField::kMemorySize)
      .def(
          "update",
          [](PotentialField& pf, const XY& position_m, float yaw_rad, const XY& target_m,
             const std::vector<ObstaclePoint>& points, uint32_t now_us) {
            const uint8_t n = static_cast<uint8_t>(points.size() > 255 ? 255 : points.size());
            return pf.update(to_vec(position_m), yaw_rad, to_vec(target_m), points.empty() ? nullptr : points.data(),
                             n, now_us);
          },
          nb::arg("position_m"), nb::arg("yaw_rad"), nb::arg("target_m"), nb::arg("points"), nb::arg("now_us"),
          "One guidance step: pose (x_m, y_m), yaw; target (x_m, y_m); this tick's echoes; clock [us].")
      .def(
          "attraction",
          [](const PotentialField& pf, const XY& position_m, const XY& target_m) {
            return to_xy(pf.attraction(to_vec(position_m), to_vec(target_m)));
          },
          nb::arg("position_m"), nb::arg("target_m"))
      .def(
          "repulsion",
          [](const PotentialField& pf, const XY& position_m, const ObstaclePoint& point) {
            return to_xy(pf.repulsion(to_vec(position_m), point));
          },
          nb::arg("position_m"), nb::arg("point"))
      .def("reset", &PotentialField::reset)
      .def("mode", &PotentialField::mode)
      .def("memory_count", &PotentialField::memory_count)
      .def(
          "memory_point",
          [](const PotentialField& pf, uint8_t i) -> std::optional<XY> {
            Vec2 q;
            if (!pf.memory_point(i, &q)) return std::nullopt;
            return to_xy(q);
          },
          nb::arg("i"), "Remembered point in slot i as (x_m, y_m), or None.")
      .def("params", &PotentialField::params, nb::rv_policy::copy)
      .def("set_params", &PotentialField::set_params, nb::arg("params"));
}

void bind_line_follower(nb::module_& g) {
  g.attr("LINE_LEFT") = kLineLeft;
  g.attr("LINE_MIDDLE") = kLineMiddle;
  g.attr("LINE_RIGHT") = kLineRight;
  g.attr("LINE_STATE_COUNT") = kLineStateCount;
  g.attr("LINE_COND_CROSS_FLAG") = kLineCondCrossFlag;
  g.attr("LINE_COND_REVERSE_DONE") = kLineCondReverseDone;
  g.attr("LINE_COND_PIVOT_DONE") = kLineCondPivotDone;
  g.attr("LINE_COND_TIMEOUT") = kLineCondTimeout;
  g.attr("LINE_COND_JUNCTION") = kLineCondJunction;
  g.attr("LINE_NO_ROW") = kLineNoRow;

  nb::enum_<LineVariant>(g, "LineVariant").value("seed", LineVariant::kSeed).value("default", LineVariant::kDefault);
  nb::enum_<LineState>(g, "LineState")
      .value("straight", LineState::kStraight)
      .value("slight_left", LineState::kSlightLeft)
      .value("slight_right", LineState::kSlightRight)
      .value("crossing", LineState::kCrossing)
      .value("fork", LineState::kFork)
      .value("reverse_left", LineState::kReverseLeft)
      .value("reverse_right", LineState::kReverseRight)
      .value("pivot_left", LineState::kPivotLeft)
      .value("pivot_right", LineState::kPivotRight)
      .value("search_left", LineState::kSearchLeft)
      .value("search_right", LineState::kSearchRight)
      .value("end", LineState::kEnd)
      .value("lost", LineState::kLost);
  nb::enum_<LineSide>(g, "LineSide").value("right", LineSide::kRight).value("left", LineSide::kLeft);
  g.def("line_state_name", &line_state_name, nb::arg("state"));

  ROVER_DEF_FIELDS(nb::class_<LineTransition>(g, "LineTransition", "One row of a line-follower table (read only)."),
                   LineTransition, ROVER_LINE_TRANSITION, ROVER_DEF_RO);
  g.def(
      "line_table",
      [](LineVariant variant) {
        uint8_t n = 0;
        const LineTransition* rows = line_table(variant, &n);
        return std::vector<LineTransition>(rows, rows + n);
      },
      nb::arg("variant"), "The rows of a variant's transition table, in evaluation order.");
  g.def("line_match", &line_match, nb::arg("variant"), nb::arg("state"), nb::arg("now_bits"), nb::arg("prev_bits"),
        nb::arg("conditions"), "Index of the first matching row, or LINE_NO_ROW.");
  g.def("line_transition", &line_transition, nb::arg("variant"), nb::arg("state"), nb::arg("now_bits"),
        nb::arg("prev_bits"), nb::arg("conditions"), nb::arg("default_side"));

  ROVER_BIND_STRUCT(g, LineFollowerParams, ROVER_LINE_FOLLOWER_PARAMS);
  g.def("line_follower_params", &line_follower_params, nb::arg("variant"));
  ROVER_BIND_STRUCT(g, LineInputs, ROVER_LINE_INPUTS);
  ROVER_BIND_STRUCT(g, LineCommand, ROVER_LINE_COMMAND);

  nb::class_<LineFollower>(g, "LineFollower", "Three-sensor line follower around the transition table.")
      .def(nb::init<const LineFollowerParams&>(), nb::arg("params") = LineFollowerParams())
      .def("step", &LineFollower::step, nb::arg("inputs"), nb::arg("now_us"))
      .def("reset", &LineFollower::reset)
      .def("state", &LineFollower::state)
      .def("previous_bits", &LineFollower::previous_bits)
      .def("params", &LineFollower::params, nb::rv_policy::copy)
      .def("set_params", &LineFollower::set_params, nb::arg("params"));
}

}  // namespace

void register_guidance(nb::module_& m) {
  auto g = m.def_submodule("guidance", "firmware/core guidance: potential field (MODEL.md 13), line follower (14)");
  bind_potential_field(g);
  bind_line_follower(g);
}
