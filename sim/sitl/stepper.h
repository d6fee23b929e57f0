// SPDX-License-Identifier: MIT
#pragma once
// The SITL stepper (ARCHITECTURE.md "One simulation step"): the plant at physics_dt_s and, every
// board_period_s, both boards' tick() in the order their firmware runs:
//   sensor suite sample (raw readings from the truth)  -> SensorBoard::tick
//   -> sensor / GPS frames into the link (latency, loss, corruption, blackouts)
//   -> MotorBoard::tick with the frames delivered by now -> status frame back through the link
//   -> the motor board's {pwm, direction} per side become the plant's SideCommands, held until
//      the next tick (kBrake drives pwm 0: motor damping brakes; kRelease lets the side coast).
// Truth is recorded every record_period_s, collisions are checked on every physics step, and the
// run ends at duration_s, at the first collision (stop_on_collision), or stop_after_reached_s
// after the target is reached / the line follower stopped. Deterministic for a given config.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rover/app/motor_board.h"
#include "rover/app/sensor_board.h"
#include "sim/link/link_channel.h"
#include "sim/plant/skid_steer_plant.h"
#include "sim/sensors/sensor_suite.h"
#include "sim/sitl/sim_config.h"
#include "sim/sitl/sim_result.h"

namespace rover {
namespace sim {

class Stepper {
 public:
  /// Copies and validates the config (std::invalid_argument naming the bad field).
  explicit Stepper(const SimConfig& config);
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  /// Run until simulated time reaches until_s (or the run ends); returns true while the run goes on.
  bool advance(double until_s);
  /// Run to the end.
  void run_to_end() { advance(_config.duration_s); }
  bool finished() const { return _finished; }
  /// Simulated time [s].
  double time_s() const { return static_cast<double>(_t_us) * 1e-6; }
  const SimConfig& config() const { return _config; }
  /// The result so far (complete once finished()).
  const SimResult& result() const { return _result; }
  /// Move the result out (the stepper is spent afterwards).
  SimResult take_result() { return std::move(_result); }

  const SkidSteerPlant& plant() const { return _plant; }
  const SensorSuite& sensors() const { return _suite; }
  const rover::app::SensorBoard& sensor_board() const { return _sensor_board; }
  const rover::app::MotorBoard& motor_board() const { return _motor_board; }
  const LinkChannel& link_to_motor() const { return _to_motor; }
  const LinkChannel& link_to_sensor() const { return _to_sensor; }

 private:
  struct Scheduled {
    std::uint64_t t_us;
    std::string kind;
    std::string detail;
  };

  void board_tick();
  void step_plant();
  void after_plant_step();
  void record();
  void emit(const char* kind, std::string detail = std::string());
  void emit_scheduled();
  void finish(const char* reason);
  void schedule_faults();

  // _config first: the suite keeps a reference to _config.world.
  SimConfig _config;
  SkidSteerPlant _plant;
  SensorSuite _suite;
  rover::app::SensorBoard _sensor_board;
  rover::app::MotorBoard _motor_board;
  LinkChannel _to_motor;
  LinkChannel _to_sensor;

  std::uint64_t _dt_us{1000};
  std::uint64_t _board_us{1000};
  std::uint64_t _record_us{20000};
  std::uint64_t _duration_us{0};
  std::uint64_t _t_us{0};
  std::uint64_t _next_board_us{0};
  std::uint64_t _next_record_us{0};
  std::uint64_t _last_record_us{~0ull};
  std::uint64_t _stop_at_us{~0ull};

  rover::app::SensorInputs _sensor_in{};
  rover::app::MotorInputs _motor_in{};
  std::uint8_t _status_buf[link::kWireBufferSize]{};
  SideCommand _cmd_left{0.0, +1, false};
  SideCommand _cmd_right{0.0, +1, false};
  // The last plant step changed nothing under these commands (see step_plant).
  bool _plant_resting{false};
  SideCommand _rest_left{};
  SideCommand _rest_right{};

  bool _has_obstacles{false};
  // Collision test skipping (after_plant_step): distance the footprint may still move without
  // touching anything, the pose it was measured from, and the footprint's half diagonal [m].
  double _clear_budget_m{0.0};
  double _prev_x_m{0.0}, _prev_y_m{0.0}, _prev_yaw_rad{0.0};
  double _half_diag_m{0.0};
  bool _has_tape{false};
  bool _line_mode{false};
  bool _colliding{false};
  bool _finished{false};
  bool _line_done{false};
  double _target_x{0.0}, _target_y{0.0};
  double _tol2{0.0};
  double _wheel_radius_m{0.0};

  std::vector<Scheduled> _scheduled;
  std::size_t _next_scheduled{0};

  SimResult _result;
  double _wall_s{0.0};
  double _cpu_s{0.0};
};

/// One run from start to end (Stepper(config).run_to_end()).
SimResult run(const SimConfig& config);

}  // namespace sim
}  // namespace rover
