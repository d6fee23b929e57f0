// SPDX-License-Identifier: MIT
#pragma once
// MPU6050 gyro z (int16 LSB) -> yaw rate [rad/s], CCW positive about z up (MODEL.md section 1: a
// z-up gyro measures phi-dot directly), with bias subtraction, a saturation flag, a frozen-sensor
// flag (the seed's MPU6050 locked the I2C bus and then repeats its last sample), and the at-rest
// bias calibration (running mean over N samples, restarted when the robot moves).
#include <stdint.h>

namespace rover {
namespace sensing {

/// MPU6050 GYRO_CONFIG FS_SEL full-scale range.
enum class GyroRange : uint8_t {
  k250Dps = 0,   ///< +-250 deg/s, 131 LSB/(deg/s)
  k500Dps = 1,   ///< +-500 deg/s, 65.5 LSB/(deg/s)
  k1000Dps = 2,  ///< +-1000 deg/s, 32.8 LSB/(deg/s)
  k2000Dps = 3,  ///< +-2000 deg/s, 16.4 LSB/(deg/s)
};

/// Sensitivity of the range [LSB/(deg/s)] (MPU6050 datasheet).
float gyro_lsb_per_dps(GyroRange range);
/// Scale of one LSB [rad/s].
float gyro_rad_s_per_lsb(GyroRange range);

struct GyroParams {
  /// Full-scale range the HAL configured.
  GyroRange range{GyroRange::k250Dps};
  /// +1 when the chip's z axis points up (chip on top of a horizontal board), -1 when mounted
  /// upside down, so that a CCW (left) turn reads positive.
  int8_t z_sign{1};
  /// Zero-rate offset in the robot frame (after z_sign), subtracted from every sample [rad/s].
  float bias_rad_s{0.0f};
  /// This many consecutive identical raw samples mark the sensor frozen; 0 disables. Noise makes a
  /// live MPU6050 change by a few LSB between samples.
  uint16_t freeze_samples{25};
};

/// Raw gyro z -> calibrated yaw rate.
class Gyro {
 public:
  explicit Gyro(const GyroParams& params = GyroParams());

  /// Convert one raw sample [LSB]; returns rate_rad_s().
  float update(int16_t raw_z);
  /// Yaw rate of the last sample, CCW positive, bias removed [rad/s].
  float rate_rad_s() const { return _rate_rad_s; }
  /// True when the last sample was at the ADC limit (+32767 or -32768): the true rate is larger.
  bool saturated() const { return _saturated; }
  /// True when the last freeze_samples samples were identical.
  bool frozen() const { return _params.freeze_samples > 0 && _repeats >= _params.freeze_samples; }
  /// Replace the bias [rad/s] (e.g. from GyroBiasCalibrator).
  void set_bias_rad_s(float bias_rad_s) { _params.bias_rad_s = bias_rad_s; }
  float bias_rad_s() const { return _params.bias_rad_s; }
  /// Signed scale, z_sign * rad_s_per_lsb [rad/s per LSB].
  float scale_rad_s_per_lsb() const { return _scale; }
  const GyroParams& params() const { return _params; }

 private:
  GyroParams _params;
  float _scale{0.0f};
  float _rate_rad_s{0.0f};
  bool _saturated{false};
  bool _have_last{false};
  int16_t _last_raw{0};
  uint16_t _repeats{0};
};

struct GyroBiasCalibratorParams {
  /// Samples averaged for the bias (200 = 4 s at 50 Hz).
  uint16_t samples{200};
  /// If max - min of the samples exceeds this the robot moved: start again [rad/s] (2 deg/s).
  float max_spread_rad_s{0.035f};
};

/// At-rest gyro bias: mean of `samples` consecutive samples whose spread stays below max_spread.
class GyroBiasCalibrator {
 public:
  explicit GyroBiasCalibrator(const GyroParams& gyro = GyroParams(),
                              const GyroBiasCalibratorParams& params = GyroBiasCalibratorParams());

  /// Add one raw sample taken at rest; returns done().
  bool add(int16_t raw_z);
  /// True once `samples` samples were averaged; later samples are ignored until restart().
  bool done() const { return _done; }
  /// Bias in the robot frame (after z_sign) [rad/s]; 0 until done().
  float bias_rad_s() const { return _bias_rad_s; }
  /// Samples in the current run.
  uint16_t count() const { return _count; }
  /// Runs abandoned because the spread exceeded max_spread_rad_s.
  uint16_t restarts() const { return _restarts; }
  /// Discard the run and the result.
  void restart();

 private:
  GyroBiasCalibratorParams _params;
  float _scale{0.0f};
  int32_t _sum{0};  // exact: 65535 samples of int16 fit
  int16_t _min{0};
  int16_t _max{0};
  uint16_t _count{0};
  uint16_t _restarts{0};
  bool _done{false};
  float _bias_rad_s{0.0f};
};

}  // namespace sensing
}  // namespace rover
