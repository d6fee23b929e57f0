// SPDX-License-Identifier: MIT
#pragma once
// HC-SR04 echo time -> range, and the obstacle point in the world from the sonar's mount on the
// robot (seed I.B.4; MODEL.md section 13): q_k = p + Rot(phi) s_k + d_k (cos(phi + g_k), sin(phi + g_k)).
// The seed used 340 m/s and no range checks (seed_sonar_params()); the default uses 343 m/s (20 degC)
// and the module's 2 cm - 4 m range.
#include <stdint.h>

#include "rover/math/vec2.h"

namespace rover {
namespace sensing {

struct SonarParams {
  /// Speed of sound [m/s] (343 at 20 degC; see speed_of_sound_m_s()).
  float speed_of_sound_m_s{343.0f};
  /// Shortest range the module resolves [m].
  float min_range_m{0.02f};
  /// Longest range the module resolves [m].
  float max_range_m{4.0f};
  /// Echoes this long or longer are the module's no-target pulse (~38 ms) or a capture timeout;
  /// 23.3 ms is the round trip to 4 m at 343 m/s [us].
  uint32_t timeout_us{23300};
};

/// The seed's conversion: 340 m/s (0.034 cm/us / 2), no range limits, no timeout.
SonarParams seed_sonar_params();

/// Speed of sound in dry air at temperature temp_c [degC] [m/s].
float speed_of_sound_m_s(float temp_c);

/// Outcome of one echo measurement.
enum class SonarStatus : uint8_t {
  kOk = 0,        ///< range within [min_range_m, max_range_m]
  kNoEcho = 1,    ///< echo_us == 0: the capture saw no pulse
  kTooClose = 2,  ///< range below min_range_m (range_m still computed)
  kTooFar = 3,    ///< range above max_range_m (range_m still computed)
  kTimeout = 4,   ///< echo_us >= timeout_us: nothing within reach
};

/// One converted echo.
struct SonarReading {
  /// Range from the sonar face [m]: echo_us * c / 2; 0 for kNoEcho.
  float range_m{0.0f};
  SonarStatus status{SonarStatus::kNoEcho};
  /// True when status == kOk (the range may be used as an obstacle).
  bool valid() const { return status == SonarStatus::kOk; }
};

/// Convert an echo pulse width [us] to a range and status.
SonarReading sonar_reading(uint32_t echo_us, const SonarParams& params = SonarParams());

/// Echo pulse width for a target at range_m [us], rounded to the nearest microsecond (for synthesis).
uint32_t sonar_echo_us(float range_m, const SonarParams& params = SonarParams());

/// Which of the three front sonars.
enum class SonarId : uint8_t { kLeft = 0, kMiddle = 1, kRight = 2 };

/// Number of sonars (SonarId values).
constexpr uint8_t kSonarCount = 3;

/// Sonar pose in the robot frame (x forward, y left, origin at the robot centre).
struct SonarMount {
  /// Forward offset [m].
  float x_m{0.0f};
  /// Left offset [m].
  float y_m{0.0f};
  /// Beam axis, CCW from the robot's forward axis [rad].
  float yaw_rad{0.0f};
};

/// Mounts of the three front sonars. Left/right are the seed's (I.B.4; MODEL.md section 13); the
/// seed does not give the middle offset, so it sits on the axis at the same 0.11 m forward.
struct SonarGeometry {
  SonarMount left{0.11f, 0.025f, 0.523598775598f};
  SonarMount middle{0.11f, 0.0f, 0.0f};
  SonarMount right{0.11f, -0.025f, -0.523598775598f};
  /// Mount of sonar `id`.
  const SonarMount& mount(SonarId id) const;
};

/// World point (ENU) of an echo at range_m from a sonar mounted at `mount` on a robot at
/// (x_m, y_m) with yaw yaw_rad (CCW from East) [m].
math::Vec2 sonar_world_point(const SonarMount& mount, float x_m, float y_m, float yaw_rad, float range_m);

/// Same, for sonar `id` of `geometry`.
math::Vec2 sonar_world_point(const SonarGeometry& geometry, SonarId id, float x_m, float y_m, float yaw_rad,
                             float range_m);

}  // namespace sensing
}  // namespace rover
