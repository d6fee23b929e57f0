// SPDX-License-Identifier: MIT
#pragma once
// What the position observers share (MODEL.md section 12). DeadReckoning, KalmanXy, Ekf and
// GpsLocator are plain classes with the same method names, so the motor board picks one by config
// without virtual calls:
//   predict(v_m_s, yaw_rate_rad_s, dt_s)      odometry step (v = mean wheel speed, gyro yaw rate)
//   update_gps(x_m, y_m, sigma_m)             GPS fix in the local ENU frame; true if used
//   update_heading(yaw_rad, sigma_rad)        absolute heading (fused or compass); true if used
//   pose(), reset(pose), status()
#include <stdint.h>

namespace rover {
namespace estimation {

/// Planar pose in the world frame (ENU): position [m], yaw CCW from East [rad] in (-pi, pi].
struct Pose {
  float x_m{0.0f};
  float y_m{0.0f};
  float yaw_rad{0.0f};
};

/// Measurement bookkeeping common to all observers.
struct ObserverStatus {
  uint32_t gps_accepted{0};
  uint32_t gps_rejected{0};
  uint32_t heading_accepted{0};
  uint32_t heading_rejected{0};
  /// Times the filter re-initialised its position on the GPS after a run of rejections.
  uint32_t gps_resets{0};
  /// Times the filter re-initialised its heading on the measurement after a run of rejections.
  uint32_t heading_resets{0};
};

/// Chi-square 99 % quantiles for 1, 2 and 3 degrees of freedom (innovation gates).
constexpr float kChi2Gate99Dim1 = 6.635f;
constexpr float kChi2Gate99Dim2 = 9.210f;
constexpr float kChi2Gate99Dim3 = 11.345f;

/// 99 % chi-square quantile for dim 1..3 (dim outside that range: the dim-3 value).
inline float chi2_gate_99(uint8_t dim) {
  return dim <= 1 ? kChi2Gate99Dim1 : (dim == 2 ? kChi2Gate99Dim2 : kChi2Gate99Dim3);
}

/// A run of consecutive rejected measurements of one kind, timed by the predict() steps, so the
/// re-initialisation rule does not depend on the sensor rate (10 rejections are 10 s of a 1 Hz GPS
/// but 0.2 s of a 50 Hz compass).
struct RejectionRun {
  /// A run must hold at least this many rejections before it can trigger a re-initialisation.
  static constexpr uint16_t kMinRejections = 3;

  uint16_t count{0};
  float duration_s{0.0f};

  void on_predict(float dt_s) {
    if (count > 0) duration_s += dt_s;
  }
  void clear() {
    count = 0;
    duration_s = 0.0f;
  }
  /// Count a rejection; true when the run has lasted reset_after_s [s] (0 = never).
  bool on_reject(float reset_after_s) {
    if (count < 0xFFFFu) ++count;
    return reset_after_s > 0.0f && count >= kMinRejections && duration_s >= reset_after_s;
  }
};

/// Horizontal 1-sigma GPS error per axis from HDOP and the receiver's range error (UERE) [m].
inline float gps_sigma_from_hdop(float hdop, float uere_m) { return hdop * uere_m; }

}  // namespace estimation
}  // namespace rover
