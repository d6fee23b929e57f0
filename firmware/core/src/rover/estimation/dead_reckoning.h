// SPDX-License-Identifier: MIT
#pragma once
// Dead reckoning from odometry (MODEL.md sections 8 and 12; seed III.B.2.a.iii).
// kDefault: exact arc over each step for constant v and yaw rate, written as
//     d = v h sinc(w h / 2) (cos(yaw + w h/2), sin(yaw + w h/2)),
//   which equals MODEL.md's (v/w)(sin(yaw + w h) - sin yaw, ...) but has no 0/0 at w -> 0, so it
//   is exact at any period and needs no straight-line branch.
// kSeed: the seed's forward Euler with the heading at the start of the step; its lateral error
//   is about v h^2 w / 2 per step (8.8 cm at 0.7 m/s, 1 rad/s, h = 0.5 s).
// The heading comes from integrating the yaw rate, or from update_heading() (the fused heading)
// after each predict().
#include <stdint.h>

#include "rover/estimation/observer.h"

namespace rover {
namespace estimation {

/// Mean tread speed of the two sides [m/s] (MODEL.md section 12).
inline float odometry_speed_m_s(float v_left_m_s, float v_right_m_s) {
  return 0.5f * (v_left_m_s + v_right_m_s);
}

/// Yaw rate from the tread speeds, r(w_r - w_l)/(alpha B) = (v_r - v_l)/(alpha B) [rad/s, CCW+].
inline float odometry_yaw_rate_rad_s(float v_left_m_s, float v_right_m_s, float alpha, float track_m) {
  return (v_right_m_s - v_left_m_s) / (alpha * track_m);
}

/// Displacement over one step in the world frame from yaw at the start, speed, yaw rate and period:
/// the exact arc for constant (v, w). Writes dx, dy [m].
void arc_step(float yaw_rad, float v_m_s, float yaw_rate_rad_s, float dt_s, float* dx_m, float* dy_m);

/// Algorithm variant of DeadReckoning: the seed's (baseline) or the project default.
enum class DeadReckoningVariant : uint8_t { kSeed = 0, kDefault = 1 };

struct DeadReckoningParams {
  /// Integration scheme: kDefault (exact arc) or kSeed (the seed's 500 ms Euler).
  DeadReckoningVariant variant{DeadReckoningVariant::kDefault};
};

class DeadReckoning {
 public:
  using Variant = DeadReckoningVariant;
  using Params = DeadReckoningParams;

  static Params default_params() { return Params(); }
  static Params seed_params() {
    Params p;
    p.variant = Variant::kSeed;
    return p;
  }

  explicit DeadReckoning(const Params& params = Params(), const Pose& initial = Pose());

  /// Advance by dt_s [s] with speed v [m/s] along the heading and yaw rate [rad/s, CCW+].
  void predict(float v_m_s, float yaw_rate_rad_s, float dt_s);
  /// Dead reckoning has no use for GPS; always false (kept for the common observer shape).
  bool update_gps(float x_m, float y_m, float sigma_m = 0.0f);
  /// Take an absolute heading [rad] (e.g. the fused one) as the current yaw; false if not finite.
  bool update_heading(float yaw_rad, float sigma_rad = 0.0f);

  void reset(const Pose& pose);
  /// Current pose estimate (world ENU).
  Pose pose() const { return _pose; }
  /// Path length travelled, sum of |v| dt [m].
  float distance_m() const { return _distance_m; }
  const ObserverStatus& status() const { return _status; }
  const Params& params() const { return _params; }

 private:
  Params _params;
  Pose _pose;
  float _distance_m{0.0f};
  ObserverStatus _status;
};

}  // namespace estimation
}  // namespace rover
