// SPDX-License-Identifier: MIT
#pragma once
// The rover's vehicle model (MODEL.md sections 3-8): PWM -> voltage -> motor torque per side,
// M omega_dot = tau - C(omega) with the shear-stress contact forces, RK4 with the friction
// re-evaluated in every stage, and the exact-arc pose update.
#include <cstdint>
#include <memory>

#include "rover/control/pwm_map.h"
#include "sim/plant/friction_table.h"
#include "sim/plant/plant_params.h"
#include "sim/plant/shear_friction.h"

namespace rover {
namespace sim {

enum class FrictionModel : std::uint8_t {
  kNone,   // rolling resistance only: the seed's simulation as listed ("or True")
  kFull,   // Gauss-Legendre shear integral in every RK4 stage
  kTable,  // precomputed shear force (FrictionTable), for speed
};

/// What the motor shield does with one side's pair of motors.
struct SideCommand {
  double pwm{0.0};      // 0..255
  int direction{+1};    // +1 forward, -1 reverse
  bool release{false};  // true: H-bridge released (coast, no torque, no braking)
};

/// Ground-truth state z = (x, y, phi, omega_l, omega_r); yaw is continuous (not wrapped).
struct PlantState {
  double x_m{0.0};
  double y_m{0.0};
  double yaw_rad{0.0};
  double omega_left_rad_s{0.0};
  double omega_right_rad_s{0.0};
};

class SkidSteerPlant {
 public:
  /// Validates params (std::invalid_argument naming the parameter).
  SkidSteerPlant(const PlantParams& params, FrictionModel friction);

  /// Advance by dt_s with the commands held constant (internally sub-stepped when stiff).
  void step(const SideCommand& left, const SideCommand& right, double dt_s);

  void reset(const PlantState& state) { _state = state; }
  const PlantState& state() const { return _state; }
  const PlantParams& params() const { return _params; }
  FrictionModel friction_model() const { return _model; }

  /// Body speed v = r (omega_l + omega_r)/2 [m/s] and yaw rate r (omega_r - omega_l)/(alpha B) [rad/s].
  double speed_m_s() const;
  double yaw_rate_rad_s() const;
  /// Signed motor voltage of a side command [V] (0 when released).
  double voltage(const SideCommand& cmd) const;
  /// Contact forces at the current state with the full quadrature (for analysis; any model).
  ContactForces contact_forces() const { return _friction.evaluate(_state.omega_left_rad_s, _state.omega_right_rad_s); }
  /// RK4 sub-steps used by the last step() (1 unless the friction was stiff).
  int last_substeps() const { return _last_substeps; }

 private:
  struct Drive {
    double volt[2];     // signed voltage per side
    double damping[2];  // motor damping per motor (0 when released)
  };
  void derivative(const Drive& drive, const double omega[2], double omega_dot[2], double force_n[2]) const;
  void longitudinal_forces(const double omega[2], double force_n[2]) const;
  int substeps_for(double dt_s) const;

  PlantParams _params;
  FrictionModel _model;
  control::PwmMap _pwm_map;
  ShearFriction _friction;
  std::shared_ptr<const FrictionTable> _table;  // shared between plants with the same contact geometry
  PlantState _state{};
  int _last_substeps{1};
  // Derived constants.
  double _minv[2][2]{};
  double _min_inertia{0.0};  // smallest eigenvalue of M, for the stiffness estimate
  double _rolling_torque_n_m{0.0};
  double _small_slip_stiffness{0.0};  // r^2 p mu b l^2 / (K r): torque per (rad/s) times |omega|
};

}  // namespace sim
}  // namespace rover
