// SPDX-License-Identifier: MIT
#pragma once
// Shared helpers of the test_sensor_*.cpp files (simworld).
#include <cmath>
#include <cstdint>

#include "rover/app/sensor_board.h"
#include "sim/sensors/sensor_suite.h"

namespace rover {
namespace sim {
namespace testing {

/// Every noise and misbehaviour off: ideal sensors.
inline SensorNoise quiet_noise() {
  SensorNoise n;
  n.encoder_jitter_us = 0.0;
  n.encoder_bounce_prob = 0.0;
  n.encoder_time_resolution_us = 1;
  n.gyro_bias_rad_s = 0.0;
  n.gyro_bias_walk_rad_s_sqrt_s = 0.0;
  n.gyro_noise_rad_s = 0.0;
  n.compass_noise_ut = 0.0;
  n.sonar_range_noise_m = 0.0;
  n.sonar_specular_miss_prob = 0.0;
  n.sonar_crosstalk_prob = 0.0;
  n.ir_ambient_walk_per_sqrt_s = 0.0;
  n.gps_walk_sigma_m = 0.0;
  n.gps_white_sigma_m = 0.0;
  n.gps_multipath_prob = 0.0;
  n.gps_speed_sigma_m_s = 0.0;
  return n;
}

/// Robot moving on a straight line / circle: pose at time t for constant v and yaw rate.
inline PlantState pose_at(double t_s, double v_m_s, double yaw_rate_rad_s, double x0 = 0.0, double y0 = 0.0,
                          double yaw0 = 0.0) {
  PlantState s;
  s.yaw_rad = yaw0 + yaw_rate_rad_s * t_s;
  if (yaw_rate_rad_s == 0.0) {
    s.x_m = x0 + v_m_s * t_s * std::cos(yaw0);
    s.y_m = y0 + v_m_s * t_s * std::sin(yaw0);
  } else {
    const double r = v_m_s / yaw_rate_rad_s;
    s.x_m = x0 + r * (std::sin(s.yaw_rad) - std::sin(yaw0));
    s.y_m = y0 - r * (std::cos(s.yaw_rad) - std::cos(yaw0));
  }
  return s;
}

}  // namespace testing
}  // namespace sim
}  // namespace rover
