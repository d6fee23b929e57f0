// SPDX-License-Identifier: MIT
#include "sim/plant/plant_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rover {
namespace sim {

#define ROVER_PARAM(name, unit, lo, hi, lo_excl, doc) {#name, unit, lo, hi, lo_excl, &PlantParams::name, doc}

const PlantParamInfo kPlantParamTable[] = {
    ROVER_PARAM(mass_kg, "kg", 0.0, 100.0, true, "vehicle mass m"),
    ROVER_PARAM(wheel_radius_m, "m", 0.0, 1.0, true, "wheel radius r"),
    ROVER_PARAM(track_m, "m", 0.0, 5.0, true, "track B, wheel centre to wheel centre"),
    ROVER_PARAM(patch_width_m, "m", 0.0, 1.0, true, "contact patch (wheel) width b"),
    ROVER_PARAM(patch_span_m, "m", 0.0, 5.0, true, "outer span L_p of the two patches of one side"),
    ROVER_PARAM(patch_gap_m, "m", 0.0, 5.0, false, "inner gap C_p between the two patches (< L_p)"),
    ROVER_PARAM(body_length_m, "m", 0.0, 5.0, true, "body length l_v"),
    ROVER_PARAM(yaw_inertia_kg_m2, "kg m^2", 0.0, 100.0, true, "yaw inertia I about the CG"),
    ROVER_PARAM(wheel_inertia_kg_m2, "kg m^2", 0.0, 10.0, false, "wheel + reflected rotor inertia J_w per side"),
    ROVER_PARAM(stall_torque_n_m_per_v, "N m/V", 0.0, 10.0, true, "stall torque per volt k_tau, per motor"),
    ROVER_PARAM(no_load_speed_rad_s_per_v, "rad/s/V", 0.0, 1000.0, true, "no-load speed per volt k_omega"),
    ROVER_PARAM(motors_per_side, "1", 1.0, 4.0, false, "motors per side n_m"),
    ROVER_PARAM(motor_torque_limit_n_m, "N m", 0.0, 100.0, false, "per-motor torque (current) limit, 0 = none"),
    ROVER_PARAM(rolling_resistance_coeff, "1", 0.0, 1.0, false, "rolling-resistance coefficient mu_r"),
    ROVER_PARAM(friction_coeff, "1", 0.0, 3.0, false, "friction coefficient mu"),
    ROVER_PARAM(shear_modulus_m, "m", 0.0, 1.0, true, "shear modulus K (a length)"),
    ROVER_PARAM(alpha, "1", 1.0, 10.0, false, "kinematic slip parameter alpha"),
    ROVER_PARAM(gravity_m_s2, "m/s^2", 0.0, 100.0, true, "gravity g"),
    ROVER_PARAM(stiction_speed_rad_s, "rad/s", 0.0, 10.0, true, "rolling-resistance ramp / stiction band"),
};
const std::size_t kPlantParamCount = sizeof(kPlantParamTable) / sizeof(kPlantParamTable[0]);

#undef ROVER_PARAM

std::string describe_range(const PlantParamInfo& info) {
  std::ostringstream os;
  os << (info.min_exclusive ? "(" : "[") << info.min << ", " << info.max << "] " << info.unit;
  return os.str();
}

void check_param(const PlantParamInfo& info, double value) {
  const bool below = info.min_exclusive ? !(value > info.min) : !(value >= info.min);
  if (!std::isfinite(value) || below || !(value <= info.max)) {
    std::ostringstream os;
    os << info.name << " = " << value << " is outside the allowed range " << describe_range(info) << " ("
       << info.doc << ")";
    throw std::invalid_argument(os.str());
  }
}

void validate(const PlantParams& params) {
  for (std::size_t i = 0; i < kPlantParamCount; ++i) {
    check_param(kPlantParamTable[i], params.*(kPlantParamTable[i].member));
  }
  if (!(params.patch_gap_m < params.patch_span_m)) {
    throw std::invalid_argument("patch_gap_m must be smaller than patch_span_m (the patches need a length)");
  }
  if (!(params.patch_width_m < params.track_m)) {
    throw std::invalid_argument("patch_width_m must be smaller than track_m (the two sides would overlap)");
  }
}

}  // namespace sim
}  // namespace rover
