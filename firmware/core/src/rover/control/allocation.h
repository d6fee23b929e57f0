// SPDX-License-Identifier: MIT
#pragma once
// Body command (v, yaw rate) -> wheel speed set-points, the inverse of the skid-steer kinematics with
// slip parameter alpha (MODEL.md sections 5 and 11), with a wheel-speed limit that keeps the turn.
#include <stdint.h>

namespace rover {
namespace control {

/// kDefault: MODEL.md section 11 (CCW yaw rate). kSeed: the seed's sign (left wheel gets +alpha B
/// yaw/2), which inverts the kinematics only for a clockwise-positive yaw rate: with the CCW heading
/// of the rest of the system it turns the heading loop into positive feedback (SEED_ERRATA #21).
/// The seed also had no wheel-speed limit.
enum class AllocationVariant : uint8_t { kSeed = 0, kDefault = 1 };

struct AllocationParams {
  AllocationVariant variant{AllocationVariant::kDefault};
  /// Wheel radius r [m].
  float wheel_radius_m{0.034f};
  /// Track B, wheel centre to wheel centre [m].
  float track_m{0.131f};
  /// Kinematic slip parameter alpha (>= 1; 1 = ideal differential drive) [-].
  float alpha{1.9f};
  /// Largest wheel speed set-point. The model's no-load speed at 10 V is k_w V - r f/(n_m b_m) =
  /// 37.9 rad/s and the measured robot is ~20 % slower, so 30 rad/s leaves the wheel PI headroom [rad/s].
  float wheel_speed_max_rad_s{30.0f};
};

/// Wheel speed set-points and the body motion they realise.
struct WheelSpeeds {
  /// Left / right wheel speed, > 0 rolls forward [rad/s].
  float left_rad_s{0.0f};
  float right_rad_s{0.0f};
  /// Body speed and CCW yaw rate actually commanded after limiting [m/s], [rad/s].
  float speed_m_s{0.0f};
  float yaw_rate_rad_s{0.0f};
  /// True when the request exceeded wheel_speed_max_rad_s and was reduced.
  bool limited{false};
};

/// Skid-steer allocation and its forward kinematics.
class Allocator {
 public:
  explicit Allocator(const AllocationParams& params = AllocationParams()) { set_params(params); }

  /// Wheel speeds for body speed v [m/s] and CCW yaw rate [rad/s]. Over the limit the speed is reduced
  /// first (keeping the turn); only if v = 0 is not enough is the turn scaled down too.
  WheelSpeeds allocate(float speed_m_s, float yaw_rate_rad_s) const;
  /// Body speed [m/s] from wheel speeds [rad/s] (MODEL.md section 5), either variant.
  float speed_m_s(float left_rad_s, float right_rad_s) const;
  /// CCW yaw rate [rad/s] from wheel speeds [rad/s], with the variant's own sign convention.
  float yaw_rate_rad_s(float left_rad_s, float right_rad_s) const;

  const AllocationParams& params() const { return _params; }
  /// 1 / wheel radius, 0 for a radius that is not positive: tread speed [m/s] -> wheel [rad/s].
  float inv_radius_per_m() const { return _inv_radius; }
  void set_params(const AllocationParams& params) {
    _params = params;
    _turn_gain = params.alpha * params.track_m / (2.0f * params.wheel_radius_m);
    _inv_radius = params.wheel_radius_m > 0.0f ? 1.0f / params.wheel_radius_m : 0.0f;
    _inv_turn_gain = 1.0f / _turn_gain;
  }

 private:
  AllocationParams _params;
  // Derived from _params once: each would be a float division per step (~30 us on the AVR).
  float _turn_gain{0.0f};      ///< alpha B / (2 r): wheel rad/s per yaw rad/s
  float _inv_radius{0.0f};     ///< 1 / r [1/m]
  float _inv_turn_gain{0.0f};  ///< 1 / _turn_gain
};

}  // namespace control
}  // namespace rover
