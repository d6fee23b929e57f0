// SPDX-License-Identifier: MIT
#include "sim/plant/open_loop.h"

#include <stdexcept>

namespace rover {
namespace sim {

OpenLoopTrace simulate_open_loop(const PlantParams& params, FrictionModel friction,
                                 const std::vector<SideCommand>& left, const std::vector<SideCommand>& right,
                                 std::size_t steps, double dt_s, const PlantState& initial) {
  auto check = [steps](const std::vector<SideCommand>& cmds, const char* name) {
    if (cmds.size() != 1 && cmds.size() != steps) {
      throw std::invalid_argument(std::string(name) + " must hold one command or one per step");
    }
  };
  check(left, "pwm_left");
  check(right, "pwm_right");
  SkidSteerPlant plant(params, friction);
  plant.reset(initial);
  OpenLoopTrace out;
  const std::size_t n = steps + 1;
  for (auto* v : {&out.time_s, &out.omega_left_rad_s, &out.omega_right_rad_s, &out.x_m, &out.y_m, &out.yaw_rad}) {
    v->reserve(n);
  }
  out.substeps.reserve(steps);
  auto record = [&](double t) {
    const PlantState& s = plant.state();
    out.time_s.push_back(t);
    out.omega_left_rad_s.push_back(s.omega_left_rad_s);
    out.omega_right_rad_s.push_back(s.omega_right_rad_s);
    out.x_m.push_back(s.x_m);
    out.y_m.push_back(s.y_m);
    out.yaw_rad.push_back(s.yaw_rad);
  };
  record(0.0);
  for (std::size_t k = 0; k < steps; ++k) {
    plant.step(left[left.size() == 1 ? 0 : k], right[right.size() == 1 ? 0 : k], dt_s);
    out.substeps.push_back(plant.last_substeps());
    record(static_cast<double>(k + 1) * dt_s);
  }
  return out;
}

}  // namespace sim
}  // namespace rover
