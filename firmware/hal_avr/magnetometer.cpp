// SPDX-License-Identifier: MIT
#include "hal_avr/magnetometer.h"

#include "hal_avr/twi.h"
#include "rover/app/board_clock.h"
#include "rover/util/flash.h"

namespace rover {
namespace hal {

namespace {

// HMC5883L registers.
constexpr uint8_t kHmcConfigA = 0x00;
constexpr uint8_t kHmcConfigB = 0x01;
constexpr uint8_t kHmcMode = 0x02;
constexpr uint8_t kHmcDataX = 0x03;
constexpr uint8_t kHmcIdA = 0x0A;
constexpr uint8_t kHmcConfigAValue = 0x70;  // 8 samples averaged, 15 Hz, normal measurement
constexpr uint8_t kHmcConfigBValue = 0x20;  // gain 1090 LSB/G (+-1.3 Ga)
constexpr uint8_t kHmcContinuous = 0x00;
// QMC5883L registers.
constexpr uint8_t kQmcData = 0x00;
constexpr uint8_t kQmcControl1 = 0x09;
constexpr uint8_t kQmcControl2 = 0x0A;
constexpr uint8_t kQmcSetReset = 0x0B;
constexpr uint8_t kQmcChipId = 0x0D;
constexpr uint8_t kQmcChipIdValue = 0xFF;
constexpr uint8_t kQmcControl1Value = 0x15;  // OSR 512 (00), 8 G (01), 50 Hz (01), continuous (01)
constexpr uint8_t kQmcSetResetValue = 0x01;  // datasheet: SET/RESET period 0x01


int16_t be16(const uint8_t* b) { return static_cast<int16_t>(static_cast<uint16_t>((b[0] << 8) | b[1])); }
int16_t le16(const uint8_t* b) { return static_cast<int16_t>(static_cast<uint16_t>((b[1] << 8) | b[0])); }

}  // namespace

#define ROVER_MAG_CHIP_NAMES(X) \
  X(MagChip::kNone, "none") X(MagChip::kHmc5883l, "hmc5883l") X(MagChip::kQmc5883l, "qmc5883l")
ROVER_NAME_FUNCTIONS(mag_chip_name, MagChip, ROVER_MAG_CHIP_NAMES, "?")

float mag_lsb_per_ut(MagChip chip) {
  // 1 G = 100 uT.
  return chip == MagChip::kQmc5883l ? 30.0f : 10.9f;
}

void hmc5883l_decode(const uint8_t* b, int16_t* x, int16_t* y, int16_t* z) {
  *x = be16(b);
  *z = be16(b + 2);
  *y = be16(b + 4);
}

bool qmc5883l_decode(const uint8_t* b, int16_t overflow_raw, int16_t* x, int16_t* y, int16_t* z) {
  const uint8_t status = b[6];
  if ((status & 0x02u) != 0) {  // OVL: some axis out of range
    *x = *y = *z = overflow_raw;
  } else {
    *x = le16(b);
    *y = le16(b + 2);
    *z = le16(b + 4);
  }
  return (status & 0x01u) != 0;
}

void Magnetometer::start(uint8_t address, uint8_t tx_len, uint8_t rx_len) {
  _xfer.set(address, _tx, tx_len, rx_len > 0 ? _rx : nullptr, rx_len);
  _io = twi_submit(&_xfer) ? Io::kQueued : Io::kUnqueued;
}

void Magnetometer::begin(uint32_t now_us) {
  _io = Io::kNone;
  _tried = false;
  restart_detection(now_us);
}

void Magnetometer::restart_detection(uint32_t now_us) {
  _chip = MagChip::kNone;
  _state = State::kProbeHmc;
  _fails = 0;
  _since_us = now_us;
}

bool Magnetometer::service(uint32_t now_us, int16_t* x, int16_t* y, int16_t* z) {
  if (_state == State::kOff) return false;
  if (_io == Io::kUnqueued) {
    if (!twi_submit(&_xfer)) return false;
    _io = Io::kQueued;
  }
  if (_io == Io::kQueued) {
    if (!_xfer.done()) return false;
    _io = Io::kNone;
    return on_done(now_us, x, y, z);
  }
  on_idle(now_us);
  return false;
}

bool Magnetometer::on_done(uint32_t now_us, int16_t* x, int16_t* y, int16_t* z) {
  switch (_state) {
    case State::kProbeHmc:
      if (_xfer.ok() && _xfer.rx_count == 3 && _rx[0] == 'H' && _rx[1] == '4' && _rx[2] == '3') {
        _chip = MagChip::kHmc5883l;
        _state = State::kConfigure;
        _step = 0;
        ++_counters.detections;
      } else {
        _state = State::kProbeQmc;
      }
      return false;
    case State::kProbeQmc:
      _tried = true;
      if (_xfer.ok() && _xfer.rx_count == 1 && _rx[0] == kQmcChipIdValue) {
        _chip = MagChip::kQmc5883l;
        _state = State::kConfigure;
        _step = 0;
        ++_counters.detections;
      } else {
        _state = State::kBackoff;
        _since_us = now_us;
      }
      return false;
    case State::kConfigure:
      if (!_xfer.ok()) {
        restart_detection(now_us);
        _state = State::kBackoff;
        return false;
      }
      if (++_step >= 3) {
        _tried = true;
        _state = State::kRunning;
        _next_read_us = now_us;
        _fails = 0;
      }
      return false;
    case State::kRunning: {
      const uint8_t want = _chip == MagChip::kQmc5883l ? 7 : 6;
      if (!_xfer.ok() || _xfer.rx_count != want) {
        ++_counters.read_errors;
        if (++_fails >= _params.fail_limit) {
          twi_request_recovery();
          restart_detection(now_us);
        }
        return false;
      }
      _fails = 0;
      if (_chip == MagChip::kQmc5883l) {
        if (!qmc5883l_decode(_rx, _params.overflow_raw, x, y, z)) return false;  // no new sample
      } else {
        hmc5883l_decode(_rx, x, y, z);
      }
      ++_counters.samples;
      return true;
    }
    case State::kOff:
    case State::kBackoff:
      break;
  }
  return false;
}

void Magnetometer::on_idle(uint32_t now_us) {
  switch (_state) {
    case State::kProbeHmc:
      _tx[0] = kHmcIdA;
      start(kHmcAddress, 1, 3);
      return;
    case State::kProbeQmc:
      _tx[0] = kQmcChipId;
      start(kQmcAddress, 1, 1);
      return;
    case State::kBackoff:
      if (app::time_reached(now_us, _since_us + _params.retry_us)) restart_detection(now_us);
      return;
    case State::kConfigure: {
      // HMC5883L: config A, config B, mode. QMC5883L: SET/RESET period, CONTROL2 defaults (no soft
      // reset, no pointer roll-over), then CONTROL1 with the mode.
      const bool hmc = _chip == MagChip::kHmc5883l;
      switch (_step) {
        case 0:
          _tx[0] = hmc ? kHmcConfigA : kQmcSetReset;
          _tx[1] = hmc ? kHmcConfigAValue : kQmcSetResetValue;
          break;
        case 1:
          _tx[0] = hmc ? kHmcConfigB : kQmcControl2;
          _tx[1] = hmc ? kHmcConfigBValue : 0x00;
          break;
        default:
          _tx[0] = hmc ? kHmcMode : kQmcControl1;
          _tx[1] = hmc ? kHmcContinuous : kQmcControl1Value;
          break;
      }
      start(hmc ? kHmcAddress : kQmcAddress, 2, 0);
      return;
    }
    case State::kRunning:
      if (app::time_reached(now_us, _next_read_us)) {
        _next_read_us = app::next_deadline(now_us, _next_read_us, _params.period_us);
        if (_chip == MagChip::kQmc5883l) {
          _tx[0] = kQmcData;
          start(kQmcAddress, 1, 7);
        } else {
          _tx[0] = kHmcDataX;
          start(kHmcAddress, 1, 6);
        }
      }
      return;
    case State::kOff:
      return;
  }
}

}  // namespace hal
}  // namespace rover
