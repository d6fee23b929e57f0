// SPDX-License-Identifier: MIT
#pragma once
// Test helpers for the board tests: raw-reading synthesis (encoder edges, gyro and compass LSB,
// sonar echoes, NMEA sentences), frame builders, and a trivial unicycle plant for closed loops.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "rover/app/motor_board.h"
#include "rover/app/sensor_board.h"
#include "rover/control/pwm_map.h"
#include "rover/link/frame_codec.h"
#include "rover/sensing/compass.h"
#include "rover/sensing/encoder_speed.h"
#include "rover/sensing/gyro.h"

namespace harness {

/// Tread travel per encoder edge with the default encoder [m].
inline double edge_m() {
  return static_cast<double>(rover::sensing::distance_per_edge_m(rover::sensing::EncoderSpeedParams()));
}

/// Emits the edge timestamps of one wheel moving at a given tread speed.
struct EdgeGen {
  double travelled_m{0.0};
  double next_m{0.0};
  bool primed{false};

  /// Edges while moving at speed_m_s during [t0_s, t0_s + dt_s) (the sign is not visible).
  void advance(double speed_m_s, double t0_s, double dt_s, std::vector<uint32_t>* out) {
    if (!primed) {
      primed = true;
      next_m = edge_m();
    }
    const double v = std::fabs(speed_m_s);
    const double end = travelled_m + v * dt_s;
    while (v > 0.0 && next_m <= end) {
      const double t = t0_s + (next_m - travelled_m) / v;
      out->push_back(static_cast<uint32_t>(std::llround(t * 1e6)));
      next_m += edge_m();
    }
    travelled_m = end;
  }
};

/// MPU6050 +-250 dps reading of a yaw rate, with +-1 LSB of dither so the frozen check stays quiet.
inline int16_t gyro_raw(double rate_rad_s, uint32_t sample) {
  const double lsb = static_cast<double>(rover::sensing::gyro_rad_s_per_lsb(rover::sensing::GyroRange::k250Dps));
  const long v = std::lround(rate_rad_s / lsb) + ((sample & 1u) != 0u ? 1 : 0);
  return static_cast<int16_t>(v < -32768 ? -32768 : (v > 32767 ? 32767 : v));
}

/// Raw magnetometer (default params: sensor axes = robot axes, 10.9 LSB/uT) for a robot at yaw.
inline void compass_raw(double yaw_rad, int16_t* x, int16_t* y, int16_t* z) {
  const rover::sensing::CompassParams p;
  const double psi = static_cast<double>(
      rover::sensing::yaw_to_compass_heading_rad(static_cast<float>(yaw_rad), p.declination_rad));
  const double h = 19.7 * static_cast<double>(p.lsb_per_ut);
  *x = static_cast<int16_t>(std::lround(h * std::cos(psi)));
  *y = static_cast<int16_t>(std::lround(h * std::sin(psi)));
  *z = static_cast<int16_t>(std::lround(-44.0 * static_cast<double>(p.lsb_per_ut)));
}

/// NMEA sentence with its checksum and CR LF, from the body between '$' and '*'.
inline std::string nmea(const std::string& body) {
  unsigned sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", sum);
  return "$" + body + tail;
}

inline std::vector<uint8_t> encode(const rover::link::SensorFrame& f) {
  std::vector<uint8_t> b(rover::link::kSensorFrameSize);
  b.resize(rover::link::encode_sensor_frame(f, b.data(), b.size()));
  return b;
}

inline std::vector<uint8_t> encode(const rover::link::GpsFrame& f) {
  std::vector<uint8_t> b(rover::link::kGpsFrameSize);
  b.resize(rover::link::encode_gps_frame(f, b.data(), b.size()));
  return b;
}

inline std::vector<uint8_t> encode(const rover::link::StatusFrame& f) {
  std::vector<uint8_t> b(rover::link::kStatusFrameSize);
  b.resize(rover::link::encode_status_frame(f, b.data(), b.size()));
  return b;
}

inline rover::app::MotorInputs frames_input(const std::vector<std::vector<uint8_t>>& frames) {
  rover::app::MotorInputs in;
  for (const auto& f : frames) in.add_frame(f.data(), f.size());
  return in;
}

/// Skid-steer robot reduced to a unicycle: each tread follows the steady speed of its PWM (MODEL.md
/// section 6: w_ss = k_w V - r f/(n_m b_m)) with a first-order lag; brake stops the tread faster.
struct Plant {
  double x_m{0.0};
  double y_m{0.0};
  double yaw_rad{0.0};
  double v_left_m_s{0.0};
  double v_right_m_s{0.0};
  double tau_s{0.1};
  double alpha{1.9};
  double track_m{0.131};
  rover::control::PwmMap pwm_map{};

  double steady_m_s(const rover::app::MotorSide& s) const {
    if (s.direction != rover::link::MotorDirection::kForward && s.direction != rover::link::MotorDirection::kBackward)
      return 0.0;
    const double v = static_cast<double>(pwm_map.voltage(static_cast<float>(s.pwm)));
    const double w = 3.840 * v - 0.034 * 0.0735 / (2.0 * 2.344e-3);
    const double speed = w > 0.0 ? 0.034 * w : 0.0;
    return s.direction == rover::link::MotorDirection::kForward ? speed : -speed;
  }

  void step(const rover::app::MotorSide& left, const rover::app::MotorSide& right, double dt_s) {
    const double tl = left.direction == rover::link::MotorDirection::kBrake ? tau_s / 3.0 : tau_s;
    const double tr = right.direction == rover::link::MotorDirection::kBrake ? tau_s / 3.0 : tau_s;
    v_left_m_s += (steady_m_s(left) - v_left_m_s) * dt_s / tl;
    v_right_m_s += (steady_m_s(right) - v_right_m_s) * dt_s / tr;
    const double v = 0.5 * (v_left_m_s + v_right_m_s);
    const double w = (v_right_m_s - v_left_m_s) / (alpha * track_m);
    x_m += v * std::cos(yaw_rad + 0.5 * w * dt_s) * dt_s;
    y_m += v * std::sin(yaw_rad + 0.5 * w * dt_s) * dt_s;
    yaw_rad = std::remainder(yaw_rad + w * dt_s, 2.0 * M_PI);
  }
  double yaw_rate_rad_s() const { return (v_right_m_s - v_left_m_s) / (alpha * track_m); }
};

/// Synthesises a sensor board's raw inputs from a plant, one tick at a time.
struct Rig {
  EdgeGen left;
  EdgeGen right;
  uint32_t samples{0};
  std::vector<uint32_t> edges_l;
  std::vector<uint32_t> edges_r;

  /// Fill `in` with the readings of [t0_s, t0_s + dt_s) (edges), sampled at the end (IMU).
  void fill(const Plant& p, double t0_s, double dt_s, rover::app::SensorInputs* in) {
    in->clear();
    edges_l.clear();
    edges_r.clear();
    left.advance(p.v_left_m_s, t0_s, dt_s, &edges_l);
    right.advance(p.v_right_m_s, t0_s, dt_s, &edges_r);
    for (uint32_t t : edges_l) in->add_edge_left(t);
    for (uint32_t t : edges_r) in->add_edge_right(t);
    in->gyro_z_raw = gyro_raw(p.yaw_rate_rad_s(), samples++);
    in->gyro_fresh = true;
    compass_raw(p.yaw_rad, &in->mag_x_raw, &in->mag_y_raw, &in->mag_z_raw);
    in->compass_fresh = true;
  }
};

}  // namespace harness
