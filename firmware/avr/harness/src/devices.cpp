// SPDX-License-Identifier: MIT
#include "devices.h"

#include <cmath>
#include <cstring>

namespace harness {
namespace {

int16_t clamp16(double v) {
  if (v > 32767.0) return 32767;
  if (v < -32768.0) return -32768;
  return static_cast<int16_t>(std::lround(v));
}

}  // namespace

// ---- MPU6050 -----------------------------------------------------------------------------------

Mpu6050::Mpu6050(Avr& avr, std::function<double(double)> rate, uint64_t seed)
    : _avr(avr), _rate(std::move(rate)), _noise(seed) {
  reset();
}

void Mpu6050::reset() {
  memset(_regs, 0, sizeof(_regs));
  _regs[0x6B] = 0x40;  // PWR_MGMT_1: SLEEP after power-up
  _regs[0x75] = 0x68;  // WHO_AM_I
}

void Mpu6050::start(uint8_t, bool read) {
  _first = !read;
  // Output registers are latched when a burst read starts, so the bytes of one sample agree.
  if (read) sample();
}

bool Mpu6050::write(uint8_t b) {
  if (_first) {
    _ptr = b & 0x7F;
    _first = false;
    return true;
  }
  ++reg_writes;
  if (_ptr == 0x6B) {
    if (b & 0x80) {  // DEVICE_RESET
      reset();
      _ptr = static_cast<uint8_t>((_ptr + 1) & 0x7F);
      return true;
    }
    if (!(b & 0x40)) woke = true;
  }
  if (_ptr != 0x75 && !(_ptr >= 0x3B && _ptr <= 0x48)) _regs[_ptr] = b;  // outputs are read-only
  _ptr = static_cast<uint8_t>((_ptr + 1) & 0x7F);
  return true;
}

void Mpu6050::sample() {
  if (_regs[0x6B] & 0x40) return;  // asleep: the output registers keep their last value
  static const double kLsbPerDps[4] = {131.0, 65.5, 32.8, 16.4};
  const double lsb = kLsbPerDps[(_regs[0x1B] >> 3) & 3];
  const double rate_dps = _rate(_avr.now_us()) * 180.0 / M_PI;
  auto put = [this](uint8_t reg, int16_t v) {
    _regs[reg] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
    _regs[reg + 1] = static_cast<uint8_t>(v & 0xFF);
  };
  static const double kAccelLsbPerG[4] = {16384.0, 8192.0, 4096.0, 2048.0};
  const double g = kAccelLsbPerG[(_regs[0x1C] >> 3) & 3];
  put(0x3B, clamp16(_noise.sym(40)));
  put(0x3D, clamp16(_noise.sym(40)));
  put(0x3F, clamp16(g + _noise.sym(40)));
  put(0x41, clamp16((25.0 - 36.53) * 340.0 + _noise.sym(5)));  // 25 degC
  put(0x43, clamp16(7 + _noise.sym(noise_lsb)));
  put(0x45, clamp16(-5 + _noise.sym(noise_lsb)));
  put(0x47, clamp16(rate_dps * lsb + bias_lsb + _noise.sym(noise_lsb)));
}

uint8_t Mpu6050::read() {
  if (_ptr == 0x47) ++gyro_reads;
  const uint8_t v = _regs[_ptr];
  _ptr = static_cast<uint8_t>((_ptr + 1) & 0x7F);
  return v;
}

// ---- HMC5883L ----------------------------------------------------------------------------------

Hmc5883l::Hmc5883l(Avr& avr, std::function<FieldSample(double)> field, uint64_t seed)
    : _avr(avr), _field(std::move(field)), _noise(seed) {
  _regs[0] = 0x10;  // CRA: 15 Hz, 1 sample
  _regs[1] = 0x20;  // CRB: gain 1090 LSB/G
  _regs[2] = 0x01;  // MODE: single measurement, then idle
  _regs[10] = 'H';
  _regs[11] = '4';
  _regs[12] = '3';
}

void Hmc5883l::start(uint8_t, bool read) {
  _first = !read;
  if (read && _ptr == 3) sample();
}

void Hmc5883l::sample() {
  const uint8_t mode = _regs[2] & 3;
  if (mode >= 2) return;  // idle: registers keep their last value
  static const double kLsbPerGauss[8] = {1370, 1090, 820, 660, 440, 390, 330, 230};
  const double lsb_per_ut = kLsbPerGauss[_regs[1] >> 5] / 100.0;
  const FieldSample f = _field(_avr.now_us());
  auto conv = [&](double ut) -> int16_t {
    const double v = std::round(ut * lsb_per_ut) + _noise.sym(2);
    return (v < -2048 || v > 2047) ? static_cast<int16_t>(-4096) : static_cast<int16_t>(v);
  };
  const int16_t x = conv(f.x_ut), y = conv(f.y_ut), z = conv(f.z_ut);
  auto put = [this](uint8_t reg, int16_t v) {
    _regs[reg] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
    _regs[reg + 1] = static_cast<uint8_t>(v & 0xFF);
  };
  put(3, x);
  put(5, z);
  put(7, y);
  _regs[9] = 0x01;  // RDY
  ++samples_read;
  if (mode == 1) _regs[2] = (_regs[2] & ~3) | 3;  // single measurement done -> idle
}

bool Hmc5883l::write(uint8_t b) {
  if (_first) {
    _ptr = b;
    _first = false;
    return true;
  }
  if (_ptr <= 2) _regs[_ptr] = b;
  ++_ptr;
  if (_ptr > 12) _ptr = 0;
  return true;
}

uint8_t Hmc5883l::read() {
  const uint8_t v = _ptr <= 12 ? _regs[_ptr] : 0;
  ++_ptr;
  if (_ptr == 9) _ptr = 3;  // reading the data block wraps back to X MSB
  if (_ptr > 12) _ptr = 0;
  return v;
}

// ---- QMC5883L ----------------------------------------------------------------------------------

Qmc5883l::Qmc5883l(Avr& avr, std::function<FieldSample(double)> field, uint64_t seed)
    : _avr(avr), _field(std::move(field)), _noise(seed) {
  _regs[0x0D] = 0xFF;  // chip id
}

void Qmc5883l::start(uint8_t, bool read) {
  _first = !read;
  if (read && (_ptr == 0 || _ptr == 6)) sample();
}

void Qmc5883l::sample() {
  if ((_regs[9] & 3) != 1) return;  // standby: no new data
  const double lsb_per_ut = ((_regs[9] >> 4) & 3) == 1 ? 30.0 : 120.0;  // 8 G : 2 G
  const FieldSample f = _field(_avr.now_us());
  auto put = [this](uint8_t reg, double ut, double lsb) {
    const int16_t v = clamp16(std::round(ut * lsb) + _noise.sym(3));
    _regs[reg] = static_cast<uint8_t>(v & 0xFF);
    _regs[reg + 1] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
  };
  put(0, f.x_ut, lsb_per_ut);
  put(2, f.y_ut, lsb_per_ut);
  put(4, f.z_ut, lsb_per_ut);
  _regs[6] = 0x01;  // DRDY
  ++samples_read;
}

bool Qmc5883l::write(uint8_t b) {
  if (_first) {
    _ptr = b;
    _first = false;
    return true;
  }
  if (_ptr == 0x0A && (b & 0x80)) {  // SOFT_RST
    memset(_regs, 0, sizeof(_regs));
    _regs[0x0D] = 0xFF;
  } else if (_ptr >= 9 && _ptr <= 0x0B) {
    _regs[_ptr] = b;
  }
  _ptr = static_cast<uint8_t>(_ptr + 1);
  return true;
}

uint8_t Qmc5883l::read() {
  const uint8_t v = _ptr < sizeof(_regs) ? _regs[_ptr] : 0;
  if (_ptr == 6) _regs[6] &= static_cast<uint8_t>(~1u);  // reading status clears DRDY
  _ptr = static_cast<uint8_t>(_ptr + 1);
  if ((_regs[0x0A] & 0x40) && _ptr > 6) _ptr = 0;  // ROL_PNT
  return v;
}

// ---- PCF8574 + HD44780 -------------------------------------------------------------------------

bool Pcf8574Lcd::write(uint8_t b) {
  if (!_init) {
    memset(_ddram, ' ', sizeof(_ddram));
    _init = true;
  }
  const bool en_fall = (_port & 0x04) && !(b & 0x04);
  _port = b;
  if (en_fall && !(b & 0x02)) nibble(static_cast<uint8_t>(b >> 4), (b & 0x01) != 0);
  return true;
}

void Pcf8574Lcd::nibble(uint8_t n, bool rs) {
  if (!_four_bit) {
    // 8-bit interface: only D7..D4 are wired, so each nibble is a whole command.
    const uint8_t cmd = static_cast<uint8_t>(n << 4);
    if ((cmd & 0xE0) == 0x20 && !(cmd & 0x10)) {
      _four_bit = true;
      _have_high = false;
    }
    ++commands;
    return;
  }
  if (!_have_high) {
    _high = n;
    _have_high = true;
    return;
  }
  _have_high = false;
  byte(static_cast<uint8_t>((_high << 4) | n), rs);
}

void Pcf8574Lcd::byte(uint8_t b, bool rs) {
  if (rs) {
    _ddram[_cursor & 0x7F] = static_cast<char>(b >= 0x20 && b < 0x7F ? b : '?');
    _cursor = static_cast<uint8_t>((_cursor + 1) & 0x7F);
    ++chars;
    return;
  }
  ++commands;
  if (b & 0x80) {
    _cursor = b & 0x7F;
  } else if (b == 0x01) {
    memset(_ddram, ' ', sizeof(_ddram));
    _cursor = 0;
  } else if ((b & 0xFE) == 0x02) {
    _cursor = 0;
  } else if ((b & 0xE0) == 0x20 && (b & 0x10)) {
    _four_bit = false;  // back to 8-bit mode (re-initialisation)
  }
}

}  // namespace harness
