// SPDX-License-Identifier: MIT
#pragma once
// Linear Kalman filter on the position (x, y) (MODEL.md section 12; seed III.B.2.a.ii).
//   predict  X = X + T u, u = v (cos phi, sin phi),  P = P + Q       (A = I, B = T I)
//   update   z = GPS (x, y), R = sigma^2 I, Joseph-form covariance update.
// The heading is an input (integrated yaw rate, or update_heading() with the fused heading).
// kDefault: displacement by the exact arc (dead_reckoning.h), Q with the heading uncertainty
//   (along track (sigma_v T)^2, across track (v sigma_phi T)^2, rotated into the world frame, plus a
//   small random-walk floor), chi-square gate at 99 % (dim 2: 9.21) against GPS jumps, and a
//   re-initialisation on the GPS when every fix has been rejected for reset_after_s (so a true
//   position error larger than the filter believes cannot lock it out for ever).
// kSeed: Euler displacement with the heading at the start of the step, Q = (sigma_v T)^2 I (no
//   heading term), every fix accepted.
#include <stdint.h>

#include "rover/estimation/observer.h"
#include "rover/math/matrix.h"

namespace rover {
namespace estimation {

/// Algorithm variant of KalmanXy: the seed's (baseline) or the project default.
enum class KalmanXyVariant : uint8_t { kSeed = 0, kDefault = 1 };

struct KalmanXyParams {
  /// Algorithm: kDefault (exact arc, heading in Q, chi-square gate) or kSeed.
  KalmanXyVariant variant{KalmanXyVariant::kDefault};
  /// Speed noise (encoder quantisation, slip) [m/s], along track.
  float sigma_v_m_s{0.05f};
  /// Heading uncertainty [rad]; gives the across-track process noise (kDefault).
  float sigma_yaw_rad{0.05f};
  /// Position random-walk floor [m^2/s] (kDefault): keeps P from collapsing while stationary.
  float q_floor_m2_s{1e-4f};
  /// GPS 1-sigma per axis when update_gps() is given sigma_m <= 0 [m].
  float gps_sigma_m{2.5f};
  /// Innovation gate on nu^T S^-1 nu; 0 disables (kDefault: chi-square 99 %, dim 2).
  float gate_chi2{kChi2Gate99Dim2};
  /// Re-initialise on the GPS once fixes have been rejected without a break for this long (and at
  /// least RejectionRun::kMinRejections of them) [s]; 0 = never. Longer than a multipath jump.
  float reset_after_s{10.0f};
  /// Initial 1-sigma per axis of the position after reset() [m].
  float initial_sigma_m{10.0f};
};

class KalmanXy {
 public:
  using Variant = KalmanXyVariant;
  using Params = KalmanXyParams;

  static Params default_params() { return Params(); }
  /// The seed's filter: Euler prediction, Q without heading term, no gating.
  static Params seed_params();

  explicit KalmanXy(const Params& params = Params(), const Pose& initial = Pose());

  /// Time update with speed [m/s] along the heading and yaw rate [rad/s, CCW+] over dt_s [s].
  void predict(float v_m_s, float yaw_rate_rad_s, float dt_s);
  /// GPS fix (local ENU) [m], 1-sigma per axis [m] (<= 0: params.gps_sigma_m); true if used.
  bool update_gps(float x_m, float y_m, float sigma_m = 0.0f);
  /// Take an absolute heading [rad] as the input heading; false if not finite.
  bool update_heading(float yaw_rad, float sigma_rad = 0.0f);

  /// Reset to pose with initial_sigma_m (or sigma_m if > 0) per axis.
  void reset(const Pose& pose, float sigma_m = 0.0f);
  Pose pose() const { return _pose; }
  /// Position covariance [m^2], world ENU.
  const math::Mat2& covariance() const { return _p; }
  /// Squared Mahalanobis distance of the last GPS innovation (accepted or not).
  float last_innovation_chi2() const { return _last_chi2; }
  const ObserverStatus& status() const { return _status; }
  const Params& params() const { return _params; }

 private:
  Params _params;
  Pose _pose;
  math::Mat2 _p{};
  float _last_chi2{0.0f};
  RejectionRun _reject_run;
  ObserverStatus _status;
};

}  // namespace estimation
}  // namespace rover
