// SPDX-License-Identifier: MIT
#pragma once
// Magnetometer (HMC5883L / QMC5883L raw x, y, z int16) -> calibrated field and heading, and the one
// place where the compass convention becomes the ENU yaw (MODEL.md section 1):
//   heading psi_m: clockwise from magnetic north, psi_m = atan2(m_left, m_forward) for a level robot;
//   yaw phi = wrap(pi/2 - psi_m - D), D = declination, east positive.
// Pipeline: sensor axes -> robot axes (forward, left, up) by the axis map -> minus the hard-iron
// offset [LSB] -> 2x2 soft-iron matrix on (forward, left) -> / lsb_per_ut. No tilt compensation: the
// robot drives on level ground. A horizontal field far from expected_field_ut (the seed's room with
// an abnormal field, motors, steel) marks the reading disturbed so heading fusion can reject it.
#include <stdint.h>

namespace rover {
namespace sensing {

/// Sensor axis (and sign) that a robot axis reads.
enum class MagAxis : uint8_t { kPlusX = 0, kMinusX = 1, kPlusY = 2, kMinusY = 3, kPlusZ = 4, kMinusZ = 5 };

struct CompassParams {
  /// Sensor axis along the robot's forward axis. Default: GY-271 breakout flat, chip up, its
  /// silkscreen X arrow forward; the HMC5883L's (X, Y, Z) is right-handed with Z up, so Y points left.
  MagAxis forward_axis{MagAxis::kPlusX};
  /// Sensor axis along the robot's left axis.
  MagAxis left_axis{MagAxis::kPlusY};
  /// Sensor axis along the robot's up axis.
  MagAxis up_axis{MagAxis::kPlusZ};
  /// Gain [LSB/uT]: HMC5883L at +-1.3 Ga = 10.9 (1090 LSB/G); QMC5883L at 2 G = 120, 8 G = 30.
  float lsb_per_ut{10.9f};
  /// Hard-iron offset in robot axes, subtracted first [LSB].
  float hard_iron_forward_lsb{0.0f};
  float hard_iron_left_lsb{0.0f};
  float hard_iron_up_lsb{0.0f};
  /// Soft-iron matrix S applied to (forward, left) after the offset: row forward, then row left.
  float soft_iron_ff{1.0f};
  float soft_iron_fl{0.0f};
  float soft_iron_lf{0.0f};
  float soft_iron_ll{1.0f};
  /// Magnetic declination, east positive [rad] (Plymouth, the seed's site: about -1.5 deg in 2016).
  float declination_rad{-0.0261799f};
  /// Expected horizontal field after calibration [uT] (Plymouth WMM: ~19.7 uT); 0 disables the check.
  float expected_field_ut{19.7f};
  /// Relative deviation of the horizontal field from expected_field_ut that marks a disturbance.
  float field_tolerance{0.25f};
  /// Raw value the chip reports for an ADC overflow on an axis (HMC5883L: -4096).
  int16_t overflow_raw{-4096};
};

/// One calibrated magnetometer sample.
struct CompassReading {
  /// Calibrated field in robot axes [uT].
  float forward_ut{0.0f};
  float left_ut{0.0f};
  float up_ut{0.0f};
  /// Horizontal field magnitude [uT].
  float horizontal_ut{0.0f};
  /// Magnetic heading, clockwise from magnetic north, in [0, 2 pi) [rad].
  float heading_rad{0.0f};
  /// Yaw, CCW from East (true), in (-pi, pi] [rad].
  float yaw_rad{0.0f};
  /// False on an overflow or a zero horizontal field (heading_rad/yaw_rad are then not updated).
  bool valid{false};
  /// True when the horizontal field is outside expected_field_ut * (1 +- field_tolerance).
  bool disturbed{false};
};

/// ENU yaw from a compass heading, phi = wrap(pi/2 - psi_m - D) [rad].
float compass_heading_to_yaw_rad(float heading_rad, float declination_rad);
/// Compass heading in [0, 2 pi) for a yaw, psi_m = pi/2 - phi - D (the inverse) [rad].
float yaw_to_compass_heading_rad(float yaw_rad, float declination_rad);

/// Raw magnetometer -> calibrated heading and yaw.
class Compass {
 public:
  explicit Compass(const CompassParams& params = CompassParams());

  /// Convert one raw sample [LSB] in the sensor's axes; returns reading().
  const CompassReading& update(int16_t raw_x, int16_t raw_y, int16_t raw_z);
  /// Last sample; heading/yaw keep their last valid values when valid is false.
  const CompassReading& reading() const { return _reading; }
  const CompassParams& params() const { return _params; }
  /// Replace the calibration (e.g. after CompassCalibrator::apply).
  void set_params(const CompassParams& params) { _params = params; }

 private:
  CompassParams _params;
  CompassReading _reading;
};

/// Raw sample mapped to robot axes by the params' axis map (no calibration) [LSB].
void compass_robot_axes(const CompassParams& params, int16_t raw_x, int16_t raw_y, int16_t raw_z,
                        float* forward_lsb, float* left_lsb, float* up_lsb);

/// On-robot calibration while the robot turns in place through at least a full turn: hard iron
/// from the min/max centre of (forward, left), soft iron as the axis scales that make the extremes
/// a circle. It cannot remove a rotated ellipse's cross term (fit the full 2x2 S offline for that);
/// the up axis offset is not observable from a level turn and is left unchanged.
class CompassCalibrator {
 public:
  explicit CompassCalibrator(const CompassParams& params = CompassParams());

  /// Add one raw sample [LSB], sensor axes; overflowed samples are skipped.
  void add(int16_t raw_x, int16_t raw_y, int16_t raw_z);
  /// Samples added.
  uint16_t count() const { return _count; }
  /// True when both horizontal axes have a nonzero span.
  bool ready() const;
  /// Write hard iron, a diagonal soft iron and expected_field_ut (the circle's radius) into
  /// *params, keeping its other fields; false (params untouched) when not ready().
  bool apply(CompassParams* params) const;
  void restart() { _count = 0; }

 private:
  CompassParams _params;
  uint16_t _count{0};
  float _min_f{0.0f}, _max_f{0.0f}, _min_l{0.0f}, _max_l{0.0f};
};

}  // namespace sensing
}  // namespace rover
