// SPDX-License-Identifier: MIT
#include "hal_avr/mpu6050.h"

#include "hal_avr/twi.h"
#include "rover/app/board_clock.h"

namespace rover {
namespace hal {

namespace {

constexpr uint8_t kRegSmplrtDiv = 0x19;
constexpr uint8_t kRegConfig = 0x1A;
constexpr uint8_t kRegGyroConfig = 0x1B;
constexpr uint8_t kRegGyroZoutH = 0x47;
constexpr uint8_t kRegPwrMgmt1 = 0x6B;
constexpr uint8_t kRegWhoAmI = 0x75;
constexpr uint8_t kDeviceReset = 0x80;
constexpr uint8_t kClockPllX = 0x01;  // wake (SLEEP = 0), clock from the X gyro PLL (datasheet advice)
constexpr uint8_t kConfigSteps = 4;


}  // namespace

void Mpu6050::start(uint8_t address, uint8_t tx_len, uint8_t rx_len) {
  _xfer.set(address, _tx, tx_len, rx_len > 0 ? _rx : nullptr, rx_len);
  _io = twi_submit(&_xfer) ? Io::kQueued : Io::kUnqueued;
}

void Mpu6050::begin(uint32_t now_us) {
  _address = 0;
  _probe_index = 0;
  _fails = 0;
  _io = Io::kNone;
  _state = Mpu6050State::kProbe;
  _since_us = now_us;
}

void Mpu6050::probe() {
  _tx[0] = kRegWhoAmI;
  start((_probe_index & 1u) == 0 ? kAddressLow : kAddressHigh, 1, 1);
}

void Mpu6050::enter_reset(uint32_t now_us) {
  _state = Mpu6050State::kReset;
  _since_us = now_us;
  _tx[0] = kRegPwrMgmt1;
  _tx[1] = kDeviceReset;
  start(_address, 2, 0);
}

void Mpu6050::enter_backoff(uint32_t now_us) {
  _state = Mpu6050State::kBackoff;
  _since_us = now_us;
}

void Mpu6050::reinit(uint32_t now_us, bool recover_bus) {
  ++_counters.reinits;
  if (recover_bus) {
    twi_request_recovery();
    ++_counters.recoveries;
  }
  _have_last = false;
  _repeats = 0;
  _fails = 0;
  // A locked-up chip may ignore the reset write; configure then fails and probing starts again.
  enter_reset(now_us);
}

bool Mpu6050::service(uint32_t now_us, int16_t* raw_z) {
  if (_state == Mpu6050State::kOff) return false;
  if (_io == Io::kUnqueued) {  // the queue was full: try again
    if (!twi_submit(&_xfer)) return false;
    _io = Io::kQueued;
  }
  if (_io == Io::kQueued) {
    if (!_xfer.done()) return false;
    _io = Io::kNone;
    return on_done(now_us, raw_z);
  }
  on_idle(now_us);
  return false;
}

bool Mpu6050::on_done(uint32_t now_us, int16_t* raw_z) {
  switch (_state) {
    case Mpu6050State::kProbe:
      if (_xfer.ok() && _xfer.rx_count == 1) {
        _address = _xfer.address;
        _who = _rx[0];
        enter_reset(now_us);
      } else if ((++_probe_index & 1u) == 0) {
        enter_backoff(now_us);  // both addresses tried
      }
      return false;

    case Mpu6050State::kConfigure:
      if (!_xfer.ok()) {
        _address = 0;
        _probe_index = 0;
        enter_backoff(now_us);
        return false;
      }
      if (++_step >= kConfigSteps) {
        _state = Mpu6050State::kRunning;
        _next_read_us = now_us;
        _fails = 0;
      }
      return false;

    case Mpu6050State::kRunning: {
      if (!_xfer.ok() || _xfer.rx_count != 2) {
        ++_counters.read_errors;
        if (++_fails >= _params.fail_limit) reinit(now_us, true);
        return false;
      }
      const int16_t raw = static_cast<int16_t>(static_cast<uint16_t>((_rx[0] << 8) | _rx[1]));
      _fails = 0;
      ++_counters.samples;
      _repeats = (_have_last && raw == _last_raw) ? static_cast<uint16_t>(_repeats + 1u) : 0;
      _have_last = true;
      _last_raw = raw;
      *raw_z = raw;
      if (_params.freeze_limit > 0 && _repeats >= _params.freeze_limit) {
        ++_counters.freezes;
        reinit(now_us, false);
      }
      return true;
    }

    case Mpu6050State::kOff:
    case Mpu6050State::kBackoff:
    case Mpu6050State::kReset:
      break;  // the reset write's outcome does not matter: wait, then configure
  }
  return false;
}

void Mpu6050::write_config_step() {
  switch (_step) {
    case 0:
      _tx[0] = kRegPwrMgmt1;
      _tx[1] = kClockPllX;
      break;
    case 1:
      _tx[0] = kRegSmplrtDiv;
      _tx[1] = _params.sample_div;
      break;
    case 2:
      _tx[0] = kRegConfig;
      _tx[1] = static_cast<uint8_t>(_params.dlpf_cfg & 0x07u);
      break;
    default:
      _tx[0] = kRegGyroConfig;
      _tx[1] = static_cast<uint8_t>(static_cast<uint8_t>(_params.range) << 3);
      break;
  }
  start(_address, 2, 0);
}

void Mpu6050::on_idle(uint32_t now_us) {
  switch (_state) {
    case Mpu6050State::kProbe:
      probe();
      return;
    case Mpu6050State::kBackoff:
      if (app::time_reached(now_us, _since_us + _params.retry_us)) {
        _state = Mpu6050State::kProbe;
        probe();
      }
      return;
    case Mpu6050State::kReset:
      if (app::time_reached(now_us, _since_us + _params.reset_wait_us)) {
        _state = Mpu6050State::kConfigure;
        _step = 0;
        write_config_step();
      }
      return;
    case Mpu6050State::kConfigure:
      write_config_step();
      return;
    case Mpu6050State::kRunning:
      if (app::time_reached(now_us, _next_read_us)) {
        _next_read_us = app::next_deadline(now_us, _next_read_us, _params.period_us);
        _tx[0] = kRegGyroZoutH;
        start(_address, 1, 2);
      }
      return;
    case Mpu6050State::kOff:
      return;
  }
}

}  // namespace hal
}  // namespace rover
