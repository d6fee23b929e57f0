// SPDX-License-Identifier: MIT
#include "rover/sensing/gyro.h"

#include "rover/math/angle.h"

namespace rover {
namespace sensing {

float gyro_lsb_per_dps(GyroRange range) {
  switch (range) {
    case GyroRange::k500Dps:
      return 65.5f;
    case GyroRange::k1000Dps:
      return 32.8f;
    case GyroRange::k2000Dps:
      return 16.4f;
    case GyroRange::k250Dps:
    default:
      return 131.0f;
  }
}

float gyro_rad_s_per_lsb(GyroRange range) { return math::kRadPerDeg / gyro_lsb_per_dps(range); }

namespace {
float signed_scale(const GyroParams& p) {
  return (p.z_sign < 0 ? -1.0f : 1.0f) * gyro_rad_s_per_lsb(p.range);
}
}  // namespace

Gyro::Gyro(const GyroParams& params) : _params(params), _scale(signed_scale(params)) {}

float Gyro::update(int16_t raw_z) {
  _saturated = raw_z == INT16_MAX || raw_z == INT16_MIN;
  if (_have_last && raw_z == _last_raw) {
    if (_repeats != UINT16_MAX) ++_repeats;
  } else {
    _repeats = 1;
  }
  _have_last = true;
  _last_raw = raw_z;
  _rate_rad_s = static_cast<float>(raw_z) * _scale - _params.bias_rad_s;
  return _rate_rad_s;
}

GyroBiasCalibrator::GyroBiasCalibrator(const GyroParams& gyro, const GyroBiasCalibratorParams& params)
    : _params(params), _scale(signed_scale(gyro)) {}

void GyroBiasCalibrator::restart() {
  _sum = 0;
  _count = 0;
  _done = false;
  _bias_rad_s = 0.0f;
}

bool GyroBiasCalibrator::add(int16_t raw_z) {
  if (_done) return true;
  if (_count == 0) {
    _min = _max = raw_z;
  } else {
    if (raw_z < _min) _min = raw_z;
    if (raw_z > _max) _max = raw_z;
  }
  const float spread_rad_s = static_cast<float>(static_cast<int32_t>(_max) - _min) *
                             (_scale < 0.0f ? -_scale : _scale);
  if (spread_rad_s > _params.max_spread_rad_s) {
    // Moved: this sample starts the next run, since the robot may be at rest again from here.
    if (_restarts != UINT16_MAX) ++_restarts;
    _sum = 0;
    _count = 0;
    _min = _max = raw_z;
  }
  _sum += raw_z;
  ++_count;
  const uint16_t needed = _params.samples > 0 ? _params.samples : 1;
  if (_count >= needed) {
    _bias_rad_s = static_cast<float>(_sum) / static_cast<float>(_count) * _scale;
    _done = true;
  }
  return _done;
}

}  // namespace sensing
}  // namespace rover
