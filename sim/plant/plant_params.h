// SPDX-License-Identifier: MIT
#pragma once
// Every parameter of the skid-steer vehicle model (MODEL.md section 2), SI units, seed values as
// defaults. One declarative table (kPlantParamTable) gives each its unit, allowed range and meaning;
// validation, the Python attributes and the docs are all generated from it.
#include <cstddef>
#include <string>

#include "rover/control/pwm_map.h"

namespace rover {
namespace sim {

struct PlantParams {
  double mass_kg{0.500};
  double wheel_radius_m{0.034};
  double track_m{0.131};                // B, wheel centre to wheel centre
  double patch_width_m{0.025};          // b
  double patch_span_m{0.125};           // L_p, outer span of the two patches of one side
  double patch_gap_m{0.115};            // C_p, inner gap between them
  double body_length_m{0.25};           // l_v (footprint; the seed's inertia formula)
  double yaw_inertia_kg_m2{0.500 * (0.25 * 0.25 + (0.131 - 0.025) * (0.131 - 0.025)) / 12.0};
  double wheel_inertia_kg_m2{0.0};      // J_w per side (wheel + gear-reflected rotor); seed: 0
  double stall_torque_n_m_per_v{0.027 / 3.0};                        // k_tau, per motor
  double no_load_speed_rad_s_per_v{110.0 / 3.0 * 2.0 * 3.14159265358979323846 / 60.0};  // k_omega
  double motors_per_side{2.0};          // n_m (4WD)
  double motor_torque_limit_n_m{0.0};   // per motor, 0 = no current limit
  double rolling_resistance_coeff{0.03};  // mu_r (the seed's code; its table says 0.015)
  double friction_coeff{0.5};           // mu
  double shear_modulus_m{5.4e-4};       // K
  double alpha{1.9};                    // kinematic slip parameter (>= 1)
  double gravity_m_s2{9.8};
  double stiction_speed_rad_s{0.05};    // omega_eps: rolling resistance ramps over this speed
  control::PwmMapParams pwm_map{};      // PWM -> voltage of the shield (shared with the firmware)

  // Derived quantities (MODEL.md section 2).
  double patch_length_m() const { return 0.5 * (patch_span_m - patch_gap_m); }
  double contact_pressure_pa() const { return mass_kg * gravity_m_s2 / (4.0 * patch_width_m * patch_length_m()); }
  double rolling_force_per_side_n() const { return rolling_resistance_coeff * mass_kg * gravity_m_s2 / 2.0; }
  double motor_damping_n_m_s() const { return stall_torque_n_m_per_v / no_load_speed_rad_s_per_v; }
};

/// One row of the parameter table: a double member with its unit, closed range and meaning.
struct PlantParamInfo {
  const char* name;
  const char* unit;
  double min;
  double max;
  bool min_exclusive;  // true: the value must be strictly greater than min
  double PlantParams::*member;
  const char* doc;
};

extern const PlantParamInfo kPlantParamTable[];
extern const std::size_t kPlantParamCount;

/// Throws std::invalid_argument naming the first bad parameter and its allowed range
/// (non-finite, out of range, or geometrically inconsistent).
void validate(const PlantParams& params);

/// Throws std::invalid_argument if value is non-finite or outside info's range.
void check_param(const PlantParamInfo& info, double value);

/// Human-readable allowed range of one parameter, e.g. "(0, 100] kg".
std::string describe_range(const PlantParamInfo& info);

}  // namespace sim
}  // namespace rover
