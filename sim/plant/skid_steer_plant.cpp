// SPDX-License-Identifier: MIT
#include "sim/plant/skid_steer_plant.h"

#include <algorithm>
#include <array>
#include <mutex>
#include <utility>
#include <vector>
#include <cmath>
#include <stdexcept>

namespace rover {
namespace sim {

namespace {
// Wheel speeds below which the small-slip friction stiffness is evaluated at this floor: the
// stiffness grows as 1/|omega| and the stiction hold takes over below it.
constexpr double kStiffnessFloorRadS = 0.05;
// Explicit RK4 is stable for h * lambda up to ~2.78; keep a margin.
constexpr double kStableStepLambda = 1.5;
constexpr int kMaxSubsteps = 64;

// Building a table costs a few thousand quadratures (milliseconds), more than simulating seconds
// with it; plants with the same contact parameters share one. The table is a pure function of
// these parameters, so the cache holds no behaviour, only work already done.
std::shared_ptr<const FrictionTable> shared_table(const PlantParams& p, const ShearFriction& friction) {
  using Key = std::array<double, 10>;
  const Key key = {p.wheel_radius_m, p.track_m, p.patch_width_m, p.patch_span_m, p.patch_gap_m,
                   p.shear_modulus_m, p.alpha, p.mass_kg * p.gravity_m_s2, p.friction_coeff,
                   static_cast<double>(friction.nodes())};
  static std::mutex mutex;
  static std::vector<std::pair<Key, std::shared_ptr<const FrictionTable>>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& entry : cache) {
    if (entry.first == key) return entry.second;
  }
  auto table = std::make_shared<const FrictionTable>(friction);
  if (cache.size() >= 8) cache.erase(cache.begin());
  cache.emplace_back(key, table);
  return table;
}
}  // namespace

SkidSteerPlant::SkidSteerPlant(const PlantParams& params, FrictionModel friction)
    : _params((validate(params), params)),
      _model(friction),
      _pwm_map(params.pwm_map),
      _friction(params, 8) {
  const PlantParams& p = _params;
  const double r2 = p.wheel_radius_m * p.wheel_radius_m;
  const double a = p.mass_kg * r2 / 4.0;
  const double b = r2 * p.yaw_inertia_kg_m2 / (p.alpha * p.track_m * p.track_m);
  const double m11 = a + b + p.wheel_inertia_kg_m2, m12 = a - b;
  const double det = m11 * m11 - m12 * m12;
  _minv[0][0] = _minv[1][1] = m11 / det;
  _minv[0][1] = _minv[1][0] = -m12 / det;
  _min_inertia = std::min(m11 + m12, m11 - m12);
  _rolling_torque_n_m = p.wheel_radius_m * p.rolling_force_per_side_n();
  const double l = p.patch_length_m();
  _small_slip_stiffness = r2 * p.contact_pressure_pa() * p.friction_coeff * p.patch_width_m * l * l /
                          (p.shear_modulus_m * p.wheel_radius_m);
  if (_model == FrictionModel::kTable) _table = shared_table(_params, _friction);
}

double SkidSteerPlant::speed_m_s() const {
  return 0.5 * _params.wheel_radius_m * (_state.omega_left_rad_s + _state.omega_right_rad_s);
}

double SkidSteerPlant::yaw_rate_rad_s() const {
  return _params.wheel_radius_m * (_state.omega_right_rad_s - _state.omega_left_rad_s) /
         (_params.alpha * _params.track_m);
}

double SkidSteerPlant::voltage(const SideCommand& cmd) const {
  if (cmd.release) return 0.0;
  return (cmd.direction < 0 ? -1.0 : 1.0) * static_cast<double>(_pwm_map.voltage(static_cast<float>(cmd.pwm)));
}

void SkidSteerPlant::longitudinal_forces(const double omega[2], double force_n[2]) const {
  switch (_model) {
    case FrictionModel::kNone:
      force_n[0] = force_n[1] = 0.0;
      return;
    case FrictionModel::kTable:
      _table->longitudinal(omega[0], omega[1], &force_n[0], &force_n[1]);
      return;
    case FrictionModel::kFull:
      _friction.longitudinal(omega[0], omega[1], &force_n[0], &force_n[1]);
      return;
  }
}

void SkidSteerPlant::derivative(const Drive& drive, const double omega[2], double omega_dot[2],
                                double force_n[2]) const {
  const PlantParams& p = _params;
  longitudinal_forces(omega, force_n);
  double net[2];
  for (int i = 0; i < 2; ++i) {
    double motor = p.stall_torque_n_m_per_v * drive.volt[i] - drive.damping[i] * omega[i];
    if (p.motor_torque_limit_n_m > 0.0) {
      motor = std::max(-p.motor_torque_limit_n_m, std::min(p.motor_torque_limit_n_m, motor));
    }
    // Rolling resistance per wheel, with the sign of that wheel's own rotation (SEED_ERRATA #7).
    const double rolling = _rolling_torque_n_m * std::tanh(omega[i] / p.stiction_speed_rad_s);
    net[i] = p.motors_per_side * motor - p.wheel_radius_m * force_n[i] - rolling;
  }
  omega_dot[0] = _minv[0][0] * net[0] + _minv[0][1] * net[1];
  omega_dot[1] = _minv[1][0] * net[0] + _minv[1][1] * net[1];
}

int SkidSteerPlant::substeps_for(double dt_s) const {
  const PlantParams& p = _params;
  // Largest decay rate of the linearised wheel dynamics: motor damping, the rolling-resistance
  // ramp and the small-slip shear stiffness (MODEL.md 7.4 "Stiffness").
  double stiffness = p.motors_per_side * p.motor_damping_n_m_s() + _rolling_torque_n_m / p.stiction_speed_rad_s;
  if (_model != FrictionModel::kNone) {
    const double slowest = std::max(kStiffnessFloorRadS, std::min(std::fabs(_state.omega_left_rad_s),
                                                                  std::fabs(_state.omega_right_rad_s)));
    stiffness += _small_slip_stiffness / slowest;
  }
  const double lambda = stiffness / _min_inertia;
  const int n = static_cast<int>(std::ceil(dt_s * lambda / kStableStepLambda));
  return std::max(1, std::min(kMaxSubsteps, n));
}

void SkidSteerPlant::step(const SideCommand& left, const SideCommand& right, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("dt_s must be a finite number > 0");
  const SideCommand* cmds[2] = {&left, &right};
  Drive drive{};
  for (int i = 0; i < 2; ++i) {
    const SideCommand& c = *cmds[i];
    if (!(c.pwm >= 0.0 && c.pwm <= 255.0)) throw std::invalid_argument("pwm must be in [0, 255]");
    drive.volt[i] = voltage(c);
    // A driven bridge at 0 V brakes through the motor's back-EMF; a released one coasts.
    drive.damping[i] = c.release ? 0.0 : _params.motor_damping_n_m_s();
  }

  const int n = substeps_for(dt_s);
  _last_substeps = n;
  const double h = dt_s / n;
  const double r = _params.wheel_radius_m, alpha_b = _params.alpha * _params.track_m;
  for (int s = 0; s < n; ++s) {
    const double w0[2] = {_state.omega_left_rad_s, _state.omega_right_rad_s};
    double k1[2], k2[2], k3[2], k4[2], w[2], force[2];
    derivative(drive, w0, k1, force);
    for (int i = 0; i < 2; ++i) w[i] = w0[i] + 0.5 * h * k1[i];
    derivative(drive, w, k2, force);
    for (int i = 0; i < 2; ++i) w[i] = w0[i] + 0.5 * h * k2[i];
    derivative(drive, w, k3, force);
    for (int i = 0; i < 2; ++i) w[i] = w0[i] + h * k3[i];
    derivative(drive, w, k4, force);
    double w1[2];
    for (int i = 0; i < 2; ++i) {
      w1[i] = w0[i] + h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
      // Stiction: a nearly stopped wheel whose drive and ground force cannot overcome rolling
      // resistance stays exactly at rest (no creep, no chatter around zero).
      const double drive_torque = _params.motors_per_side * _params.stall_torque_n_m_per_v * drive.volt[i] -
                                  r * force[i];
      if (std::fabs(w1[i]) < _params.stiction_speed_rad_s && std::fabs(drive_torque) <= _rolling_torque_n_m &&
          (w1[i] * w0[i] <= 0.0 || std::fabs(w1[i]) <= std::fabs(w0[i]))) {
        w1[i] = 0.0;
      }
    }
    // Exact arc over the sub-step with the mean body speed and yaw rate (MODEL.md section 8).
    const double v = 0.25 * r * (w0[0] + w0[1] + w1[0] + w1[1]);
    const double yaw_rate = 0.5 * r * ((w0[1] - w0[0]) + (w1[1] - w1[0])) / alpha_b;
    const double yaw0 = _state.yaw_rad;
    if (std::fabs(yaw_rate) > 1e-9) {
      const double radius = v / yaw_rate;
      _state.x_m += radius * (std::sin(yaw0 + yaw_rate * h) - std::sin(yaw0));
      _state.y_m -= radius * (std::cos(yaw0 + yaw_rate * h) - std::cos(yaw0));
    } else {
      _state.x_m += v * h * std::cos(yaw0);
      _state.y_m += v * h * std::sin(yaw0);
    }
    _state.yaw_rad = yaw0 + yaw_rate * h;
    _state.omega_left_rad_s = w1[0];
    _state.omega_right_rad_s = w1[1];
  }
}

}  // namespace sim
}  // namespace rover
