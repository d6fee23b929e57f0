// SPDX-License-Identifier: MIT
// Bindings of the vehicle model (sim/plant). Translation only.
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <sstream>
#include <utility>

#include "helpers.h"
#include "register.h"
#include "sim/plant/open_loop.h"
#include "sim/plant/skid_steer_plant.h"

namespace nb = nanobind;
using megarover_bindings::to_numpy;
using namespace rover::sim;

namespace {

std::string repr_params(const PlantParams& p) {
  std::ostringstream os;
  os << "PlantParams(";
  for (std::size_t i = 0; i < kPlantParamCount; ++i) {
    os << (i ? ", " : "") << kPlantParamTable[i].name << "=" << p.*(kPlantParamTable[i].member);
  }
  os << ")";
  return os.str();
}

}  // namespace

void register_plant(nb::module_& m) {
  auto sim = m.def_submodule("sim", "Vehicle model and simulator (host only)");

  nb::enum_<FrictionModel>(sim, "FrictionModel")
      .value("none", FrictionModel::kNone)
      .value("full", FrictionModel::kFull)
      .value("table", FrictionModel::kTable);

  auto params = nb::class_<PlantParams>(sim, "PlantParams").def(nb::init<>());
  for (std::size_t i = 0; i < kPlantParamCount; ++i) {
    const PlantParamInfo* info = &kPlantParamTable[i];
    params.def_prop_rw(
        info->name, [info](const PlantParams& p) { return p.*(info->member); },
        [info](PlantParams& p, double value) {
          check_param(*info, value);
          p.*(info->member) = value;
        },
        info->doc);
  }
  params.def("patch_length_m", &PlantParams::patch_length_m)
      .def("contact_pressure_pa", &PlantParams::contact_pressure_pa)
      .def("rolling_force_per_side_n", &PlantParams::rolling_force_per_side_n)
      .def("motor_damping_n_m_s", &PlantParams::motor_damping_n_m_s)
      .def("__repr__", &repr_params);

  sim.def("param_table", []() {
    nb::list rows;
    for (std::size_t i = 0; i < kPlantParamCount; ++i) {
      const PlantParamInfo& info = kPlantParamTable[i];
      nb::dict row;
      row["name"] = info.name;
      row["unit"] = info.unit;
      row["min"] = info.min;
      row["max"] = info.max;
      row["min_exclusive"] = info.min_exclusive;
      row["range"] = describe_range(info);
      row["doc"] = info.doc;
      row["default"] = PlantParams{}.*(info.member);
      rows.append(row);
    }
    return rows;
  });
  sim.def("validate", &validate, nb::arg("params"));

  nb::class_<SideCommand>(sim, "SideCommand")
      .def(nb::init<>())
      .def("__init__", [](SideCommand* c, double pwm, int direction, bool release) {
        new (c) SideCommand{pwm, direction, release};
      }, nb::arg("pwm"), nb::arg("direction") = 1, nb::arg("release") = false)
      .def_rw("pwm", &SideCommand::pwm)
      .def_rw("direction", &SideCommand::direction)
      .def_rw("release", &SideCommand::release);

  nb::class_<PlantState>(sim, "PlantState")
      .def(nb::init<>())
      .def_rw("x_m", &PlantState::x_m)
      .def_rw("y_m", &PlantState::y_m)
      .def_rw("yaw_rad", &PlantState::yaw_rad)
      .def_rw("omega_left_rad_s", &PlantState::omega_left_rad_s)
      .def_rw("omega_right_rad_s", &PlantState::omega_right_rad_s)
      .def("__repr__", [](const PlantState& s) {
        std::ostringstream os;
        os << "PlantState(x_m=" << s.x_m << ", y_m=" << s.y_m << ", yaw_rad=" << s.yaw_rad
           << ", omega_left_rad_s=" << s.omega_left_rad_s << ", omega_right_rad_s=" << s.omega_right_rad_s << ")";
        return os.str();
      });

  nb::class_<SideForces>(sim, "SideForces")
      .def_ro("longitudinal_n", &SideForces::longitudinal_n)
      .def_ro("lateral_n", &SideForces::lateral_n)
      .def_ro("yaw_moment_n_m", &SideForces::yaw_moment_n_m);
  nb::class_<ContactForces>(sim, "ContactForces")
      .def_ro("left", &ContactForces::left)
      .def_ro("right", &ContactForces::right)
      .def("yaw_moment_n_m", &ContactForces::yaw_moment_n_m);

  nb::class_<ShearFriction>(sim, "ShearFriction")
      .def(nb::init<const PlantParams&, int>(), nb::arg("params"), nb::arg("nodes") = 8)
      .def("side", &ShearFriction::side, nb::arg("v_m_s"), nb::arg("yaw_rate_rad_s"), nb::arg("omega_rad_s"),
           nb::arg("side_sign"))
      .def("evaluate", &ShearFriction::evaluate, nb::arg("omega_left_rad_s"), nb::arg("omega_right_rad_s"))
      .def("nodes", &ShearFriction::nodes);

  nb::class_<SkidSteerPlant>(sim, "SkidSteerPlant")
      .def(nb::init<const PlantParams&, FrictionModel>(), nb::arg("params"), nb::arg("friction"))
      .def("step", &SkidSteerPlant::step, nb::arg("left"), nb::arg("right"), nb::arg("dt_s"))
      .def("reset", &SkidSteerPlant::reset, nb::arg("state"))
      .def_prop_ro("state", &SkidSteerPlant::state)
      .def_prop_ro("params", &SkidSteerPlant::params)
      .def_prop_ro("friction_model", &SkidSteerPlant::friction_model)
      .def("speed_m_s", &SkidSteerPlant::speed_m_s)
      .def("yaw_rate_rad_s", &SkidSteerPlant::yaw_rate_rad_s)
      .def("voltage", &SkidSteerPlant::voltage, nb::arg("command"))
      .def("contact_forces", &SkidSteerPlant::contact_forces)
      .def("last_substeps", &SkidSteerPlant::last_substeps);

  sim.def(
      "simulate_open_loop",
      [](const PlantParams& params, FrictionModel friction, const std::vector<SideCommand>& left,
         const std::vector<SideCommand>& right, std::size_t steps, double dt_s, const PlantState& initial) {
        OpenLoopTrace t = simulate_open_loop(params, friction, left, right, steps, dt_s, initial);
        nb::dict out;
        out["time_s"] = to_numpy(std::move(t.time_s));
        out["omega_left_rad_s"] = to_numpy(std::move(t.omega_left_rad_s));
        out["omega_right_rad_s"] = to_numpy(std::move(t.omega_right_rad_s));
        out["x_m"] = to_numpy(std::move(t.x_m));
        out["y_m"] = to_numpy(std::move(t.y_m));
        out["yaw_rad"] = to_numpy(std::move(t.yaw_rad));
        out["substeps"] = to_numpy(std::move(t.substeps));
        return out;
      },
      nb::arg("params"), nb::arg("friction"), nb::arg("left"), nb::arg("right"), nb::arg("steps"), nb::arg("dt_s"),
      nb::arg("initial"));
}
