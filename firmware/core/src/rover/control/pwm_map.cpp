// SPDX-License-Identifier: MIT
#include "rover/control/pwm_map.h"

#include "rover/util/scalar.h"

namespace rover {
namespace control {

namespace {
constexpr uint8_t kSteps = PwmMap::kTableSize - 1;
// The inverse is tabulated from the polynomial sampled this many times finer, linearly between
// samples: 0.005 counts of the table's error, one evaluation per sample (the map is monotone).
constexpr uint8_t kOversample = 4;
}  // namespace

PwmMap::PwmMap(const PwmMapParams& params) : _params(params) { tabulate_inverse(); }

float PwmMap::polynomial(float u) const {
  const PwmMapParams& p = _params;
  return (((p.c4 * u + p.c3) * u + p.c2) * u + p.c1) * u + p.c0;
}

void PwmMap::tabulate_inverse() {
  const float u0 = _params.dead_band_pwm;
  _v_min = polynomial(u0);
  _v_max = polynomial(kPwmMax);
  const float span = _v_max - _v_min;
  _steps_per_volt = span > 0.0f ? static_cast<float>(kSteps) / span : 0.0f;
  // Walk the fine samples once: entry i is where the polyline of samples reaches v_min + i dv.
  const uint16_t samples = static_cast<uint16_t>(kSteps) * kOversample;
  const float du = (kPwmMax - u0) / static_cast<float>(samples);
  float u_prev = u0, v_prev = _v_min;
  uint16_t k = 1;
  float u_next = u0 + du, v_next = polynomial(u_next);
  _pwm[0] = u0;
  for (uint8_t i = 1; i < kSteps; ++i) {
    const float v = _v_min + span * (static_cast<float>(i) / static_cast<float>(kSteps));
    while (v_next < v && k < samples) {
      u_prev = u_next;
      v_prev = v_next;
      ++k;
      u_next = k == samples ? kPwmMax : u0 + du * static_cast<float>(k);
      v_next = polynomial(u_next);
    }
    const float dv = v_next - v_prev;
    _pwm[i] = dv > 0.0f ? u_prev + (u_next - u_prev) * ((v - v_prev) / dv) : u_prev;
  }
  _pwm[kSteps] = kPwmMax;
}

float PwmMap::voltage(float pwm) const {
  const float u = util::clamp(pwm, 0.0f, kPwmMax);
  if (u < _params.dead_band_pwm) return 0.0f;
  return util::max_of(polynomial(u), 0.0f);
}

float PwmMap::pwm_for_voltage(float v) const {
  if (!(v >= _v_min)) return 0.0f;  // below the dead band (or NaN): the caller decides
  if (v >= _v_max) return kPwmMax;
  const float x = (v - _v_min) * _steps_per_volt;  // in [0, kSteps) here
  uint8_t i = static_cast<uint8_t>(x);
  if (i >= kSteps) i = kSteps - 1;  // rounding at the top end
  const float frac = x - static_cast<float>(i);
  return _pwm[i] + frac * (_pwm[i + 1] - _pwm[i]);
}

}  // namespace control
}  // namespace rover
