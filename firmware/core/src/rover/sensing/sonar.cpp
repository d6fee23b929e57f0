// SPDX-License-Identifier: MIT
#include "rover/sensing/sonar.h"

#include <math.h>

namespace rover {
namespace sensing {

SonarParams seed_sonar_params() {
  SonarParams p;
  p.speed_of_sound_m_s = 340.0f;
  p.min_range_m = 0.0f;
  p.max_range_m = 1.0e9f;
  p.timeout_us = UINT32_MAX;
  return p;
}

float speed_of_sound_m_s(float temp_c) {
  // c = 331.3 sqrt(1 + T/273.15): ideal-gas law for dry air, good to ~0.1 % from -20 to 40 degC.
  const float ratio = 1.0f + temp_c / 273.15f;
  return ratio > 0.0f ? 331.3f * sqrtf(ratio) : 0.0f;
}

SonarReading sonar_reading(uint32_t echo_us, const SonarParams& params) {
  SonarReading r;
  if (echo_us == 0) {
    r.status = SonarStatus::kNoEcho;
    return r;
  }
  // Half the round trip; echo_us < 2^24 stays exact in a float.
  r.range_m = static_cast<float>(echo_us) * 1e-6f * params.speed_of_sound_m_s * 0.5f;
  if (echo_us >= params.timeout_us) {
    r.status = SonarStatus::kTimeout;
  } else if (r.range_m < params.min_range_m) {
    r.status = SonarStatus::kTooClose;
  } else if (r.range_m > params.max_range_m) {
    r.status = SonarStatus::kTooFar;
  } else {
    r.status = SonarStatus::kOk;
  }
  return r;
}

uint32_t sonar_echo_us(float range_m, const SonarParams& params) {
  if (!(range_m > 0.0f) || !(params.speed_of_sound_m_s > 0.0f)) return 0;
  const float echo_us = 2.0f * range_m / params.speed_of_sound_m_s * 1e6f + 0.5f;
  if (echo_us >= 4294967040.0f) return UINT32_MAX;  // largest float below 2^32
  return static_cast<uint32_t>(echo_us);
}

const SonarMount& SonarGeometry::mount(SonarId id) const {
  switch (id) {
    case SonarId::kLeft:
      return left;
    case SonarId::kRight:
      return right;
    case SonarId::kMiddle:
    default:
      return middle;
  }
}

math::Vec2 sonar_world_point(const SonarMount& mount, float x_m, float y_m, float yaw_rad, float range_m) {
  const math::Vec2 origin = math::Vec2(x_m, y_m) + math::Vec2(mount.x_m, mount.y_m).rotated(yaw_rad);
  return origin + math::Vec2::from_polar(range_m, yaw_rad + mount.yaw_rad);
}

math::Vec2 sonar_world_point(const SonarGeometry& geometry, SonarId id, float x_m, float y_m, float yaw_rad,
                             float range_m) {
  return sonar_world_point(geometry.mount(id), x_m, y_m, yaw_rad, range_m);
}

}  // namespace sensing
}  // namespace rover
