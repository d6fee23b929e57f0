// SPDX-License-Identifier: MIT
#include "rover/control/allocation.h"

#include <math.h>

#include "rover/util/float_bits.h"
#include "rover/util/scalar.h"

namespace rover {
namespace control {

WheelSpeeds Allocator::allocate(float speed_m_s, float yaw_rate_rad_s) const {
  WheelSpeeds out;
  const AllocationParams& p = _params;
  if (!util::is_finite_bits(speed_m_s) || !util::is_finite_bits(yaw_rate_rad_s) || !(p.wheel_radius_m > 0.0f)) {
    out.limited = true;  // refuse garbage: stand still
    return out;
  }
  const float turn_gain = _turn_gain;  // (rad/s wheel) per (rad/s yaw)
  float mean = speed_m_s * _inv_radius;
  float half_diff = turn_gain * yaw_rate_rad_s;  // right minus left, halved (default sign)

  if (p.variant == AllocationVariant::kDefault) {
    const float w_max = util::max_of(p.wheel_speed_max_rad_s, 0.0f);
    if (fabsf(half_diff) > w_max) {
      // Even a pivot cannot turn this fast: pivot at the limit.
      out.limited = true;
      half_diff = util::sign_of(half_diff) * w_max;
      mean = 0.0f;
    } else {
      const float mean_max = w_max - fabsf(half_diff);
      if (fabsf(mean) > mean_max) {
        out.limited = true;
        mean = util::sign_of(mean) * mean_max;
      }
    }
    out.left_rad_s = mean - half_diff;
    out.right_rad_s = mean + half_diff;
  } else {
    out.left_rad_s = mean + half_diff;
    out.right_rad_s = mean - half_diff;
  }
  out.speed_m_s = mean * p.wheel_radius_m;
  out.yaw_rate_rad_s = turn_gain > 0.0f ? half_diff * _inv_turn_gain : 0.0f;
  return out;
}

float Allocator::speed_m_s(float left_rad_s, float right_rad_s) const {
  return _params.wheel_radius_m * (left_rad_s + right_rad_s) * 0.5f;
}

float Allocator::yaw_rate_rad_s(float left_rad_s, float right_rad_s) const {
  const float denom = _params.alpha * _params.track_m;
  if (!(denom > 0.0f)) return 0.0f;
  const float diff = _params.variant == AllocationVariant::kDefault ? right_rad_s - left_rad_s
                                                                     : left_rad_s - right_rad_s;
  return _params.wheel_radius_m * diff / denom;
}

}  // namespace control
}  // namespace rover
