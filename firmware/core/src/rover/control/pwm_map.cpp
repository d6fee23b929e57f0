// SPDX-License-Identifier: MIT
#include "rover/control/pwm_map.h"

#include "rover/util/scalar.h"

namespace rover {
namespace control {

namespace {
float table_pwm(const PwmMapParams& p, uint8_t i) {
  const float step = (PwmMap::kPwmMax - p.dead_band_pwm) / static_cast<float>(PwmMap::kTableSize - 1);
  return p.dead_band_pwm + step * static_cast<float>(i);
}
}  // namespace

PwmMap::PwmMap(const PwmMapParams& params) : _params(params) {
  for (uint8_t i = 0; i < kTableSize; ++i) {
    const float u = table_pwm(_params, i);
    const PwmMapParams& p = _params;
    _volt[i] = (((p.c4 * u + p.c3) * u + p.c2) * u + p.c1) * u + p.c0;
  }
}

float PwmMap::voltage(float pwm) const {
  const float u = util::clamp(pwm, 0.0f, kPwmMax);
  if (u < _params.dead_band_pwm) return 0.0f;
  const PwmMapParams& p = _params;
  const float v = (((p.c4 * u + p.c3) * u + p.c2) * u + p.c1) * u + p.c0;
  return util::max_of(v, 0.0f);
}

float PwmMap::pwm_for_voltage(float v) const {
  if (!(v >= _volt[0])) return 0.0f;  // below the dead band (or NaN): the caller decides
  if (v >= _volt[kTableSize - 1]) return kPwmMax;
  uint8_t lo = 0, hi = kTableSize - 1;
  while (hi - lo > 1) {
    const uint8_t mid = static_cast<uint8_t>((lo + hi) / 2);
    if (_volt[mid] <= v) lo = mid; else hi = mid;
  }
  const float frac = (v - _volt[lo]) / (_volt[hi] - _volt[lo]);
  const float u_lo = table_pwm(_params, lo), u_hi = table_pwm(_params, hi);
  return u_lo + frac * (u_hi - u_lo);
}

}  // namespace control
}  // namespace rover
