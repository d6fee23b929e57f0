// SPDX-License-Identifier: MIT
#pragma once
// The seed's GPS "locator" (seed III.B.2.a.i, function ComputeXY): GPS fused with dead reckoning.
// Dead reckoning gives the displacement d_n since the start; each GPS fix p_k translated back by
// d_k, s_k = p_k - d_k, is a sample of the START position; their mean is p0_hat; the estimate is
// p_hat_n = p0_hat + d_n. Before the first fix the estimate is the initial pose plus d_n.
// kSeed: p0_hat is the plain mean of ALL samples, each fix accepted, Euler dead reckoning.
//   Flaws: (1) the weight of a new fix is 1/n, so after minutes the locator stops listening and the
//   dead-reckoning drift in d_n (which grows with distance) is never corrected; (2) one GPS jump
//   enters the mean unfiltered (the seed notes "cannot be used with too many GPS disturbances").
// kDefault: fading-memory mean (gain 1/min(n, window_samples), i.e. the plain mean until the window
//   fills, then an exponential average over ~window_samples fixes) so drift is tracked; samples
//   farther than gate_m from p0_hat are rejected once gate_min_samples fixes were averaged, and
//   reacquire_after rejections in a row restart the mean on the current fix; exact-arc odometry.
#include <stdint.h>

#include "rover/estimation/observer.h"

namespace rover {
namespace estimation {

/// Algorithm variant of GpsLocator: the seed's (baseline) or the project default.
enum class GpsLocatorVariant : uint8_t { kSeed = 0, kDefault = 1 };

struct GpsLocatorParams {
  /// Algorithm: kDefault (fading mean, gate, exact arc) or kSeed (mean of all fixes).
  GpsLocatorVariant variant{GpsLocatorVariant::kDefault};
  /// Fading-memory length in fixes (kDefault); at 1 Hz, about two minutes.
  uint16_t window_samples{120};
  /// Reject a translated fix farther than this from the start estimate [m]; 0 disables (kDefault).
  float gate_m{8.0f};
  /// Fixes averaged before the gate applies.
  uint16_t gate_min_samples{5};
  /// Consecutive rejections after which the mean restarts on the current fix; 0 = never.
  uint16_t reacquire_after{10};
};

class GpsLocator {
 public:
  using Variant = GpsLocatorVariant;
  using Params = GpsLocatorParams;

  static Params default_params() { return Params(); }
  /// The seed's locator: mean of all samples, no gate, Euler odometry.
  static Params seed_params();

  explicit GpsLocator(const Params& params = Params(), const Pose& initial = Pose());

  /// Odometry step: speed [m/s], yaw rate [rad/s, CCW+], dt_s [s].
  void predict(float v_m_s, float yaw_rate_rad_s, float dt_s);
  /// GPS fix (local ENU) [m]; sigma_m is not used (every fix weighs the same). True if used.
  bool update_gps(float x_m, float y_m, float sigma_m = 0.0f);
  /// Take an absolute heading [rad] as the odometry heading; false if not finite.
  bool update_heading(float yaw_rad, float sigma_rad = 0.0f);

  void reset(const Pose& pose);
  /// Estimate p0_hat + d_n, with the odometry heading.
  Pose pose() const;
  /// Current estimate of the start position (x, y) [m] (the initial pose before the first fix).
  float start_x_m() const { return _start_x_m; }
  float start_y_m() const { return _start_y_m; }
  /// Dead-reckoned displacement since reset() [m].
  float displacement_x_m() const { return _dx_m; }
  float displacement_y_m() const { return _dy_m; }
  /// Fixes in the current mean.
  uint32_t samples() const { return _samples; }
  const ObserverStatus& status() const { return _status; }
  const Params& params() const { return _params; }

 private:
  Params _params;
  float _start_x_m{0.0f};
  float _start_y_m{0.0f};
  float _dx_m{0.0f};
  float _dy_m{0.0f};
  float _yaw_rad{0.0f};
  uint32_t _samples{0};
  uint16_t _reject_run{0};
  ObserverStatus _status;
};

}  // namespace estimation
}  // namespace rover
