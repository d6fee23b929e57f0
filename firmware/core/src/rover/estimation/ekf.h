// SPDX-License-Identifier: MIT
#pragma once
// Extended Kalman filter on X = (x, y, phi) with input u = (v, gyro yaw rate) (MODEL.md section 12;
// seed Annex - Observer, whose equations were an image only).
//   predict  phi_m = phi + T w/2,  X- = X + T (v cos phi_m, v sin phi_m, w)
//            A = df/dX = [[1,0,-T v sin phi_m],[0,1,T v cos phi_m],[0,0,1]],  G = df/du
//            Gamma- = A Gamma A^T + G diag(sigma_v^2, sigma_g^2) G^T (+ a small floor)
//   update   any subset of y = (x_GPS, y_GPS, phi_compass); C = those rows of I; the angle
//            innovation is wrapped; S = C Gamma- C^T + R; Joseph form for Gamma.
// kDefault rejects an update when nu^T S^-1 nu > chi2_0.99(dim nu) (6.63, 9.21, 11.34): the GPS noise
//   is not Gaussian. When GPS (or heading) updates have been rejected without a break for
//   gps_reset_after_s (heading_reset_after_s), those states are re-initialised on the measurement:
//   the filter was wrong, not the sensor.
// kSeed: Euler prediction (phi_m = phi), no gate, no floor.
#include <stdint.h>

#include "rover/estimation/observer.h"
#include "rover/math/matrix.h"

namespace rover {
namespace estimation {

/// Algorithm variant of Ekf: the seed's (baseline) or the project default.
enum class EkfVariant : uint8_t { kSeed = 0, kDefault = 1 };

struct EkfParams {
  /// Algorithm: kDefault (mid-step heading, chi-square gate) or kSeed (plain EKF).
  EkfVariant variant{EkfVariant::kDefault};
  /// Speed input noise [m/s].
  float sigma_v_m_s{0.05f};
  /// Gyro yaw-rate input noise [rad/s].
  float sigma_gyro_rad_s{0.02f};
  /// Position random-walk floor [m^2/s] (kDefault): slip and bumps the odometry does not see.
  float q_pos_m2_s{1e-4f};
  /// Heading random-walk floor [rad^2/s] (kDefault): residual gyro-bias drift.
  float q_yaw_rad2_s{2.5e-5f};
  /// GPS 1-sigma per axis when update_gps() is given sigma_m <= 0 [m].
  float gps_sigma_m{2.5f};
  /// Heading measurement 1-sigma when update_heading() is given sigma_rad <= 0 [rad].
  float heading_sigma_rad{0.087f};
  /// Use the chi-square 99 % gate (kDefault).
  bool gate{true};
  /// Re-initialise the position on the GPS after this long of uninterrupted rejections [s]; 0 = never.
  float gps_reset_after_s{10.0f};
  /// Re-initialise the heading on the measurement after this long of rejections [s]; 0 = never.
  /// Matches the heading fusion's re-open time, so a disturbance shorter than that is coasted through.
  float heading_reset_after_s{5.0f};
  /// Initial 1-sigma of the position [m] and heading [rad] after reset().
  float initial_sigma_m{10.0f};
  float initial_sigma_yaw_rad{0.5f};
};

class Ekf {
 public:
  using Variant = EkfVariant;
  using Params = EkfParams;

  /// Which rows of y = (x_GPS, y_GPS, phi) an update carries (bit mask).
  enum Row : uint8_t { kRowX = 1u, kRowY = 2u, kRowYaw = 4u, kRowsGps = 3u, kRowsAll = 7u };

  /// Outcome of an update.
  enum class UpdateResult : uint8_t { kAccepted = 0, kRejected = 1, kReset = 2, kInvalid = 3 };

  static Params default_params() { return Params(); }
  /// Standard EKF as the seed describes it: Euler prediction, every measurement accepted.
  static Params seed_params();

  explicit Ekf(const Params& params = Params(), const Pose& initial = Pose());

  /// Time update with speed [m/s] and gyro yaw rate [rad/s, CCW+] over dt_s [s].
  void predict(float v_m_s, float yaw_rate_rad_s, float dt_s);
  /// GPS fix (local ENU) [m], 1-sigma per axis [m] (<= 0: params); true if used (accepted or reset).
  bool update_gps(float x_m, float y_m, float sigma_m = 0.0f);
  /// Absolute heading [rad, ENU] with 1-sigma [rad] (<= 0: params); true if used.
  bool update_heading(float yaw_rad, float sigma_rad = 0.0f);
  /// General update: rows in `rows` (Row bits), y and 1-sigma indexed by state (x, y, phi); entries
  /// of rows not selected are ignored.
  UpdateResult update(uint8_t rows, const float y[3], const float sigma[3]);

  void reset(const Pose& pose, float sigma_m = 0.0f, float sigma_yaw_rad = 0.0f);
  Pose pose() const;
  /// State covariance Gamma, order (x [m], y [m], phi [rad]).
  const math::Mat3& covariance() const {
    settle();
    return _gamma;
  }
  /// Propagate the covariance of the last predict() now, if not done yet (updates and covariance()
  /// do it on demand): lets a caller move that work out of a time-critical step. Same values.
  void settle() const;
  /// True while the last predict()'s covariance propagation is still to be done.
  bool unsettled() const { return _pending.active; }
  /// cos and sin of the current heading estimate, when predict() left them cheap to get (from its
  /// mid-step cos/sin, turned by the rest of the step); false (and nothing written) after an update
  /// or reset: the caller then computes them. Saves two transcendental calls (~0.25 ms on the AVR).
  bool heading_cos_sin(float* cos_yaw, float* sin_yaw) const;
  /// Squared Mahalanobis distance of the last innovation (accepted or not).
  float last_innovation_chi2() const { return _last_chi2; }
  const ObserverStatus& status() const { return _status; }
  const Params& params() const { return _params; }

 private:
  template <uint8_t M>
  UpdateResult update_rows(const uint8_t* idx, const float* y, const float* var);
  void count(uint8_t rows, UpdateResult result);

  /// Linearisation of a predict() whose covariance propagation is outstanding.
  struct Pending {
    float t{0.0f};   ///< dt [s]
    float tv{0.0f};  ///< dt v [m]
    float c{1.0f};   ///< cos, sin of the mid-step heading
    float s{0.0f};
    bool active{false};
    /// Heading advance from the mid-step heading to the predicted one [rad].
    float rest_rad{0.0f};
    /// c, s and rest_rad describe the current heading (no update since the prediction).
    bool trig_valid{false};
  };

  Params _params;
  math::ColVec3 _x{};
  // Mutable: settle() is the lazy completion of predict(), also reached through covariance().
  mutable math::Mat3 _gamma{};
  mutable Pending _pending{};
  float _last_chi2{0.0f};
  RejectionRun _gps_run;
  RejectionRun _yaw_run;
  ObserverStatus _status;
};

}  // namespace estimation
}  // namespace rover
