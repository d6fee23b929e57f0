// SPDX-License-Identifier: MIT
#pragma once
// Everything one closed-loop SITL run needs (SITL.md "SITL run"): the vehicle, the world, the
// sensors and their faults, the link and its faults, the boards' configuration, and when to stop.
// Built by megarover.sitl from a scenario; run by rover::sim::Stepper / rover::sim::run.
#include <cstdint>

#include "rover/app/board_config.h"
#include "rover/app/motor_board.h"
#include "rover/app/sensor_board.h"
#include "sim/link/link_channel.h"
#include "sim/plant/plant_params.h"
#include "sim/plant/skid_steer_plant.h"
#include "sim/sensors/sensor_suite.h"
#include "sim/world/world.h"

namespace rover {
namespace sim {

struct SimConfig {
  /// Simulated time after which the run ends (outcome "timeout" unless something ended it) [s].
  double duration_s{60.0};
  /// Plant integration step; at most board_period_s, which it should divide [s].
  double physics_dt_s{0.001};
  /// Period of both boards' loop(): each tick()s this often (the sketches' loops) [s].
  double board_period_s{0.001};
  /// One seed for every random stream of the run (sensors, both link directions).
  std::uint64_t seed{1};

  PlantParams plant{};
  FrictionModel friction{FrictionModel::kFull};
  /// Truth at t = 0, world ENU (yaw continuous; the boards learn it from the compass).
  PlantState initial{};

  /// Modes of both boards (task, observer, variants, target) and their robot constants.
  rover::app::BoardConfig board{};
  rover::app::SensorBoardParams sensor_board{};
  rover::app::MotorBoardParams motor_board{};

  World world{};
  SensorNoise noise{};
  SensorFaults sensor_faults{};
  LinkParams link{};

  /// Sample period of the recorded arrays [s] (0: every board tick).
  double record_period_s{0.02};
  /// Keep the sensor board's SD log rows (and the header) in the result.
  bool record_log{true};
  /// Robot footprint for collisions and clearance (rectangle centred on the CG) [m].
  double robot_length_m{0.25};
  double robot_width_m{0.16};
  /// Target mode: "reached" by truth when the CG is this close to the target [m].
  double target_tolerance_m{0.35};
  /// End the run at the first contact with an obstacle.
  bool stop_on_collision{true};
  /// Keep running this long after the target is reached / the line follower stopped, so the
  /// braking and the settled pose are recorded [s].
  double stop_after_reached_s{1.0};
};

/// Throws std::invalid_argument naming the first bad field (durations, steps, footprint, plant
/// parameters, link parameters, board config).
void validate(const SimConfig& config);

/// Target in the world frame, as the motor board places it: a relative target is (x ahead, y left)
/// of the initial truth pose; a GPS target is projected about the world's GPS origin [m].
void world_target_m(const SimConfig& config, double* x_m, double* y_m);

}  // namespace sim
}  // namespace rover
