// SPDX-License-Identifier: MIT
#include "rover/control/pwm_map.h"

#include "rover/util/scalar.h"

namespace rover {
namespace control {

namespace {
// kTableSize - 1 = 32 steps: multiplying by 1/32 is exact, and a float division costs ~30 us on the AVR.
static_assert(PwmMap::kTableSize == 33, "the step reciprocal below is exact only for a power of two");
constexpr float kInvSteps = 1.0f / 32.0f;

float table_step(const PwmMapParams& p) { return (PwmMap::kPwmMax - p.dead_band_pwm) * kInvSteps; }
}  // namespace

PwmMap::PwmMap(const PwmMapParams& params) : _params(params), _step(table_step(params)) {
  for (uint8_t i = 0; i < kTableSize; ++i) {
    const float u = table_pwm(i);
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
  const float u_lo = table_pwm(lo), u_hi = table_pwm(hi);
  return u_lo + frac * (u_hi - u_lo);
}

}  // namespace control
}  // namespace rover
