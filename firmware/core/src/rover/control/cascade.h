// SPDX-License-Identifier: MIT
#pragma once
// The motor board's controller (MODEL.md section 11): heading PID (derivative on the gyro rate) ->
// yaw-rate set-point -> wheel-speed allocation with alpha -> per-side wheel PI with feed-forward
// u_ff(w) = V^-1((w + r f/(n_m b_m))/k_w) -> PWM 0..255 and a direction per side.
#include <stdint.h>

#include "rover/control/allocation.h"
#include "rover/control/pid.h"
#include "rover/control/pwm_map.h"

namespace rover {
namespace control {

/// kDefault: section 11 tuned for T_s = 20 ms. kSeed: the seed's annex gains (2, 6, -0.1) and
/// (3, 0.3, 1.2), derivative of the error, no anti-windup, no feed-forward, and its allocation sign.
/// With the CCW heading used everywhere else the seed variant is UNSTABLE (positive heading feedback,
/// SEED_ERRATA #21-24); it is kept only as the measured baseline.
enum class CascadeVariant : uint8_t { kSeed = 0, kDefault = 1 };

/// What the controller is asked to hold.
enum class CascadeMode : uint8_t {
  kStop = 0,     ///< brake both sides, reset every integrator
  kHeading = 1,  ///< hold speed_m_s and heading_rad (target reaching)
  kYawRate = 2,  ///< hold speed_m_s and yaw_rate_rad_s directly (line following, pivots)
};

/// H-bridge command per side (values chosen to match the seed's AFMotor FORWARD/BACKWARD/BRAKE meaning).
enum class MotorDirection : int8_t { kBackward = -1, kBrake = 0, kForward = 1 };

/// Gains of the heading loop for a variant: output is the yaw-rate set-point [rad/s], error in rad.
PidParams heading_pid_params(CascadeVariant variant);
/// Gains of each wheel loop for a variant: output is signed PWM, error in rad/s.
PidParams wheel_pid_params(CascadeVariant variant);
/// Allocation settings for a variant (kSeed: the seed's sign, no wheel-speed limit).
AllocationParams allocation_params(CascadeVariant variant);

struct CascadeParams {
  /// r, B, alpha, wheel-speed limit and allocation sign.
  AllocationParams allocation{allocation_params(CascadeVariant::kDefault)};
  /// Heading -> yaw-rate PID. Default Kp 3 /s, Ki 0.3 /s^2, Kd 0.3 s on the gyro, |out| <= 2.5 rad/s.
  PidParams heading{heading_pid_params(CascadeVariant::kDefault)};
  /// Wheel-speed PI. Default Kp 4, Ki 40 /s [PWM per rad/s], |I| <= 100, |out| <= 255.
  PidParams wheel{wheel_pid_params(CascadeVariant::kDefault)};
  /// PWM <-> voltage map of the shield (dead band 55).
  PwmMapParams pwm_map{};
  /// No-load speed per volt at the wheel, k_w [rad/s/V].
  float k_omega_rad_s_v{3.840f};
  /// Motor damping per motor at the wheel, b_m = k_tau/k_w [N m s/rad].
  float motor_damping_nm_s_rad{2.344e-3f};
  /// Motors per side, n_m (4WD) [-].
  float motors_per_side{2.0f};
  /// Rolling resistance per side, f = mu_r m g/2 [N].
  float rolling_resistance_n{0.0735f};
  /// Add the model feed-forward u_ff (the seed had none).
  bool feedforward{true};
  /// A side whose set-point is below this brakes and resets its integrator [rad/s].
  float stop_wheel_speed_rad_s{0.5f};
};

/// Full parameter set of a variant (robot constants identical, structure and gains differ).
CascadeParams cascade_params(CascadeVariant variant);

/// Desired motion.
struct CascadeSetpoint {
  CascadeMode mode{CascadeMode::kStop};
  /// Desired forward speed v_d [m/s].
  float speed_m_s{0.0f};
  /// Desired yaw phi_d, world ENU, CCW from East [rad] (kHeading).
  float heading_rad{0.0f};
  /// Desired CCW yaw rate [rad/s] (kYawRate).
  float yaw_rate_rad_s{0.0f};
};

/// Measured state, this tick.
struct CascadeMeasurement {
  /// Estimated yaw phi, world ENU, CCW from East [rad].
  float yaw_rad{0.0f};
  /// Gyro z rate, CCW positive [rad/s].
  float yaw_rate_rad_s{0.0f};
  /// Encoder wheel speeds w_i = v_i / r, > 0 forward [rad/s].
  float wheel_left_rad_s{0.0f};
  float wheel_right_rad_s{0.0f};
};

/// One side's actuator command.
struct SideCommand {
  /// PWM magnitude 0..255; 0 also when |u| is inside the dead band (the motor would not turn).
  uint8_t pwm{0};
  MotorDirection direction{MotorDirection::kBrake};
  /// Signed PI + feed-forward command before the dead band and rounding [PWM].
  float command_pwm{0.0f};
  /// Feed-forward part [PWM, signed].
  float feedforward_pwm{0.0f};
};

struct CascadeOutput {
  SideCommand left;
  SideCommand right;
  /// Yaw-rate set-point fed to the allocation (heading PID output or the direct command) [rad/s].
  float yaw_rate_cmd_rad_s{0.0f};
  /// Wrapped heading error phi_d - phi (0 unless kHeading) [rad].
  float heading_error_rad{0.0f};
  /// Wheel-speed set-points after limiting.
  WheelSpeeds wheels{};
};

/// Heading -> yaw rate -> wheel speeds -> PWM cascade. Call update() once per control tick.
class Cascade {
 public:
  explicit Cascade(const CascadeParams& params = CascadeParams());

  /// One control step of dt_s [s]. Non-finite inputs or dt_s <= 0 brake both sides.
  CascadeOutput update(const CascadeSetpoint& setpoint, const CascadeMeasurement& measurement, float dt_s);
  /// Signed feed-forward PWM for a wheel speed [rad/s]: 0 while the needed voltage is in the dead band.
  float feedforward_pwm(float wheel_speed_rad_s) const;
  /// Reset all integrators and derivative memories.
  void reset();

  const CascadeParams& params() const { return _params; }
  const Allocator& allocator() const { return _allocator; }
  void set_params(const CascadeParams& params);
  const Pid& heading_pid() const { return _heading; }
  const Pid& left_pid() const { return _left; }
  const Pid& right_pid() const { return _right; }

 private:
  SideCommand side_step(Pid* pid, float wheel_cmd_rad_s, float wheel_meas_rad_s, float dt_s);
  /// Wheel speed lost to rolling resistance, r f / (n_m b_m) [rad/s] (0 without damping).
  static float loss_rad_s(const CascadeParams& p);

  CascadeParams _params;
  Allocator _allocator;
  PwmMap _pwm_map;
  Pid _heading;
  Pid _left;
  Pid _right;
  // Derived from _params once: the feed-forward runs twice per step, a division each (~30 us on the AVR).
  float _loss_rad_s{0.0f};   ///< loss_rad_s(_params) [rad/s]
  float _inv_k_omega{0.0f};  ///< 1 / k_omega_rad_s_v [V s/rad]
};

}  // namespace control
}  // namespace rover
