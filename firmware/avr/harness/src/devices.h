// SPDX-License-Identifier: MIT
#pragma once
// I2C devices at register level, as the firmware's drivers see them: MPU6050 (gyro z),
// HMC5883L and QMC5883L (magnetometer), and a PCF8574 LCD backpack whose HD44780 4-bit traffic
// is decoded back into the two text lines.
#include <cstdint>
#include <functional>
#include <string>

#include "twi.h"

namespace harness {

/// Deterministic noise source (xorshift64*), so every run of the harness is identical.
class Noise {
 public:
  explicit Noise(uint64_t seed) : _s(seed ? seed : 1) {}
  uint64_t next() {
    _s ^= _s >> 12;
    _s ^= _s << 25;
    _s ^= _s >> 27;
    return _s * 2685821657736338717ull;
  }
  /// Uniform integer in [-n, n].
  int sym(int n) { return n <= 0 ? 0 : static_cast<int>(next() % static_cast<uint64_t>(2 * n + 1)) - n; }

 private:
  uint64_t _s;
};

/// MPU6050 at 0x68 (AD0 low): register file with WHO_AM_I, PWR_MGMT_1 (sleep, reset),
/// GYRO_CONFIG (full scale), live accel / temperature / gyro output registers.
class Mpu6050 : public I2cDevice {
 public:
  /// rate(t_us) = true yaw rate about the chip's z axis (up) [rad/s].
  Mpu6050(Avr& avr, std::function<double(double)> rate, uint64_t seed);
  bool answers(uint8_t a) const override { return present && a == address; }
  void start(uint8_t a, bool read) override;
  bool write(uint8_t b) override;
  uint8_t read() override;
  void stop() override { _first = false; }
  std::string name() const override { return "mpu6050"; }

  uint8_t address{0x68};
  bool present{true};
  /// Constant zero-rate offset of this chip [LSB] and the noise amplitude [LSB].
  int bias_lsb{-12};
  int noise_lsb{3};
  /// Register reads of GYRO_ZOUT_H (one per sample the firmware took) and writes seen.
  uint64_t gyro_reads{0};
  uint64_t reg_writes{0};
  bool woke{false};  ///< PWR_MGMT_1 sleep bit cleared at least once
  uint8_t gyro_config() const { return _regs[0x1B]; }

 private:
  void reset();
  void sample();
  Avr& _avr;
  std::function<double(double)> _rate;
  Noise _noise;
  uint8_t _regs[128]{};
  uint8_t _ptr{0};
  bool _first{false};
};

/// Magnetic field the compass chips measure: sensor axes x forward, y left, z up [uT].
struct FieldSample {
  double x_ut, y_ut, z_ut;
};

/// HMC5883L at 0x1E: CRA/CRB (gain)/MODE, data X Z Y big-endian, status, ID "H43".
class Hmc5883l : public I2cDevice {
 public:
  Hmc5883l(Avr& avr, std::function<FieldSample(double)> field, uint64_t seed);
  bool answers(uint8_t a) const override { return present && a == 0x1E; }
  void start(uint8_t a, bool read) override;
  bool write(uint8_t b) override;
  uint8_t read() override;
  void stop() override { _first = false; }
  std::string name() const override { return "hmc5883l"; }
  bool present{true};
  uint64_t samples_read{0};
  uint8_t mode() const { return _regs[2]; }

 private:
  void sample();
  Avr& _avr;
  std::function<FieldSample(double)> _field;
  Noise _noise;
  uint8_t _regs[13]{};
  uint8_t _ptr{0};
  bool _first{false};
};

/// QMC5883L at 0x0D: data X Y Z little-endian, status (DRDY), CR1 (mode, range), CR2, chip id.
class Qmc5883l : public I2cDevice {
 public:
  Qmc5883l(Avr& avr, std::function<FieldSample(double)> field, uint64_t seed);
  bool answers(uint8_t a) const override { return present && a == 0x0D; }
  void start(uint8_t a, bool read) override;
  bool write(uint8_t b) override;
  uint8_t read() override;
  void stop() override { _first = false; }
  std::string name() const override { return "qmc5883l"; }
  bool present{true};
  uint64_t samples_read{0};
  uint8_t control1() const { return _regs[9]; }

 private:
  void sample();
  Avr& _avr;
  std::function<FieldSample(double)> _field;
  Noise _noise;
  uint8_t _regs[14]{};
  uint8_t _ptr{0};
  bool _first{false};
};

/// PCF8574 LCD backpack (P0 RS, P1 RW, P2 EN, P3 backlight, P4..P7 = D4..D7) driving an HD44780
/// in 4-bit mode; decodes the text the firmware writes.
class Pcf8574Lcd : public I2cDevice {
 public:
  explicit Pcf8574Lcd(uint8_t addr7) : _addr(addr7) {
    for (char& c : _ddram) c = ' ';
    _init = true;
  }
  bool answers(uint8_t a) const override { return a == _addr; }
  bool write(uint8_t b) override;
  uint8_t read() override { return _port; }
  std::string name() const override { return "pcf8574_lcd"; }
  std::string line(int n) const { return std::string(_ddram + (n ? 0x40 : 0), 16); }
  uint64_t commands{0};
  uint64_t chars{0};
  bool backlight() const { return _port & 0x08; }

 private:
  void nibble(uint8_t n, bool rs);
  void byte(uint8_t b, bool rs);
  uint8_t _addr;
  uint8_t _port{0xFF};
  bool _four_bit{false};
  bool _have_high{false};
  uint8_t _high{0};
  uint8_t _cursor{0};
  char _ddram[0x80];
  bool _init{false};
};

}  // namespace harness
