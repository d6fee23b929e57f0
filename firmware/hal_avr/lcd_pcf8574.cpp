// SPDX-License-Identifier: MIT
#include "hal_avr/lcd_pcf8574.h"

#include "hal_avr/twi.h"
#include "rover/app/board_clock.h"
#include "rover/util/flash.h"

namespace rover {
namespace hal {

namespace {


// Probe order: the two usual addresses first.
const uint8_t kProbeAddresses[] ROVER_PROGMEM = {0x27, 0x3F, 0x20, 0x21, 0x22, 0x23, 0x24, 0x25,
                                                 0x26, 0x38, 0x39, 0x3A, 0x3B, 0x3C, 0x3D, 0x3E};
constexpr uint8_t kProbeCount = sizeof kProbeAddresses;

// HD44780 initialisation by instruction (datasheet figure 24) for 4-bit mode, then the setup.
// Each step: a value (bit 7 set = a 4-bit write of the low nibble, one of the 8-bit-mode resets;
// else a full command byte) and the execution time to wait before the next write [us].
const uint8_t kInitValue[] ROVER_PROGMEM = {
    0x83, 0x83, 0x83, 0x82,
    0x28,  // function set: 4-bit, 2 lines, 5x8 dots
    0x08,  // display off
    0x01,  // clear (1.52 ms)
    0x06,  // entry mode: increment, no shift
    0x0C,  // display on, cursor off, blink off
};
const uint16_t kInitWaitUs[] ROVER_PROGMEM = {4500, 150, 150, 150, 60, 60, 2000, 60, 60};
constexpr uint8_t kInitSteps = sizeof kInitValue;
static_assert(sizeof kInitWaitUs == 2 * sizeof kInitValue, "one wait per init step");

char printable(char c) { return (c >= 0x20 && c <= 0x7E) ? c : '?'; }

}  // namespace

void lcd_encode_nibble(uint8_t nibble, bool rs, bool backlight, uint8_t* out) {
  const uint8_t d =
      static_cast<uint8_t>(((nibble & 0x0Fu) << 4) | (rs ? kLcdRs : 0u) | (backlight ? kLcdBacklight : 0u));
  out[0] = d;
  out[1] = static_cast<uint8_t>(d | kLcdEnable);
  out[2] = d;
}

void lcd_encode_byte(uint8_t value, bool rs, bool backlight, uint8_t* out) {
  lcd_encode_nibble(static_cast<uint8_t>(value >> 4), rs, backlight, out);
  const uint8_t lo =
      static_cast<uint8_t>(((value & 0x0Fu) << 4) | (rs ? kLcdRs : 0u) | (backlight ? kLcdBacklight : 0u));
  out[3] = static_cast<uint8_t>(lo | kLcdEnable);
  out[4] = lo;
}

void LcdPcf8574::begin(uint32_t now_us) {
  _begin_us = now_us;
  _io = Io::kNone;
  _probe_index = 0;
  _address = _params.address;
  _state = State::kProbe;
  for (uint8_t r = 0; r < kLcdRows; ++r) {
    for (uint8_t c = 0; c < kLcdCols; ++c) {
      if (_want[r][c] == '\0') _want[r][c] = ' ';
      _shown[r][c] = ' ';
    }
    _shown[r][kLcdCols] = '\0';
  }
}

void LcdPcf8574::set_text(const char* line1, const char* line2) {
  const char* lines[kLcdRows] = {line1, line2};
  for (uint8_t r = 0; r < kLcdRows; ++r) {
    const char* s = lines[r];
    bool end = s == nullptr;
    for (uint8_t c = 0; c < kLcdCols; ++c) {
      if (!end && s[c] == '\0') end = true;
      _want[r][c] = end ? ' ' : printable(s[c]);
    }
  }
}

bool LcdPcf8574::up_to_date() const { return _state == State::kRunning && !next_cell(nullptr, nullptr); }

bool LcdPcf8574::next_cell(uint8_t* row, uint8_t* col) const {
  // Prefer the cell under the cursor, so that runs of changed characters need one cursor move.
  if (_cur_col < kLcdCols && _want[_cur_row][_cur_col] != _shown[_cur_row][_cur_col]) {
    if (row != nullptr) *row = _cur_row;
    if (col != nullptr) *col = _cur_col;
    return true;
  }
  for (uint8_t r = 0; r < kLcdRows; ++r) {
    for (uint8_t c = 0; c < kLcdCols; ++c) {
      if (_want[r][c] != _shown[r][c]) {
        if (row != nullptr) *row = r;
        if (col != nullptr) *col = c;
        return true;
      }
    }
  }
  return false;
}

void LcdPcf8574::start(uint8_t tx_len) {
  _xfer.set(_address, _tx, tx_len, nullptr, 0);
  _io = twi_submit(&_xfer) ? Io::kQueued : Io::kUnqueued;
}

void LcdPcf8574::service(uint32_t now_us) {
  if (_state == State::kOff) return;
  if (_io == Io::kUnqueued) {
    if (!twi_submit(&_xfer)) return;
    _io = Io::kQueued;
  }
  if (_io == Io::kQueued) {
    if (!_xfer.done()) return;
    _io = Io::kNone;
    on_done(now_us);
    return;
  }
  on_idle(now_us);
}

void LcdPcf8574::on_done(uint32_t now_us) {
  const bool ok = _xfer.ok();
  switch (_state) {
    case State::kProbe:
      if (ok) {
        _state = State::kInit;
        _step = 0;
        _wait_until_us = _begin_us + _params.power_on_us;
        return;
      }
      if (_params.address != 0 || ++_probe_index >= kProbeCount) {
        ++_failures;
        _state = State::kBackoff;
        _wait_until_us = now_us + _params.retry_us;
      }
      return;
    case State::kInit:
      if (!ok) break;
      _wait_until_us = now_us + util::flash_u16(&kInitWaitUs[_step]);
      if (++_step >= kInitSteps) {
        _state = State::kRunning;
        for (uint8_t r = 0; r < kLcdRows; ++r) {
          for (uint8_t c = 0; c < kLcdCols; ++c) _shown[r][c] = ' ';
        }
        _cur_row = 0;
        _cur_col = 0;  // clear homes the cursor
      }
      return;
    case State::kRunning:
      if (!ok) break;
      if (_w_is_char) {
        _shown[_w_row][_w_col] = _w_char;
        _cur_row = _w_row;
        _cur_col = static_cast<uint8_t>(_w_col + 1u);
      } else {
        _cur_row = _w_row;
        _cur_col = _w_col;
      }
      return;
    case State::kOff:
    case State::kBackoff:
      return;
  }
  // A failed write: the display may be gone or garbled; start over after a pause.
  ++_failures;
  _state = State::kBackoff;
  _wait_until_us = now_us + _params.retry_us;
}

void LcdPcf8574::on_idle(uint32_t now_us) {
  switch (_state) {
    case State::kProbe:
      if (_params.address == 0) _address = util::flash_byte(&kProbeAddresses[_probe_index]);
      _tx[0] = 0x00;  // all pins low, backlight off: harmless to any PCF8574
      start(1);
      return;
    case State::kBackoff:
      if (app::time_reached(now_us, _wait_until_us)) begin(now_us);
      return;
    case State::kInit: {
      if (!app::time_reached(now_us, _wait_until_us)) return;
      const uint8_t v = util::flash_byte(&kInitValue[_step]);
      if ((v & 0x80u) != 0) {
        lcd_encode_nibble(static_cast<uint8_t>(v & 0x0Fu), false, _params.backlight, _tx);
        start(3);
      } else {
        lcd_encode_byte(v, false, _params.backlight, _tx);
        start(5);
      }
      return;
    }
    case State::kRunning: {
      uint8_t row = 0;
      uint8_t col = 0;
      if (!next_cell(&row, &col)) return;
      _w_row = row;
      _w_col = col;
      if (_cur_row == row && _cur_col == col) {
        _w_is_char = true;
        _w_char = _want[row][col];
        lcd_encode_byte(static_cast<uint8_t>(_w_char), true, _params.backlight, _tx);
      } else {
        _w_is_char = false;
        lcd_encode_byte(static_cast<uint8_t>(0x80u | (row == 0 ? 0x00u : 0x40u) | col), false, _params.backlight, _tx);
      }
      start(5);
      return;
    }
    case State::kOff:
      return;
  }
}

}  // namespace hal
}  // namespace rover
