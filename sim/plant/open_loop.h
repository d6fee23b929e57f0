// SPDX-License-Identifier: MIT
#pragma once
// Open-loop runs of the plant: a command sequence in, the full trace out (for the Python API).
#include <vector>

#include "sim/plant/skid_steer_plant.h"

namespace rover {
namespace sim {

struct OpenLoopTrace {
  std::vector<double> time_s;             // n + 1 samples, from the initial state
  std::vector<double> omega_left_rad_s;
  std::vector<double> omega_right_rad_s;
  std::vector<double> x_m;
  std::vector<double> y_m;
  std::vector<double> yaw_rad;            // continuous
  std::vector<int> substeps;              // RK4 sub-steps per step (n entries)
};

/// Runs `steps` steps of dt_s. left/right hold either one command (held throughout) or one per step.
OpenLoopTrace simulate_open_loop(const PlantParams& params, FrictionModel friction,
                                 const std::vector<SideCommand>& left, const std::vector<SideCommand>& right,
                                 std::size_t steps, double dt_s, const PlantState& initial);

}  // namespace sim
}  // namespace rover
