// SPDX-License-Identifier: MIT
#pragma once
// 16x2 HD44780 character LCD behind a PCF8574 I2C expander (the seed's YwRobot LCM1602 backpack:
// P0 RS, P1 RW, P2 E, P3 backlight, P4..P7 = D4..D7; address 0x27, or 0x3F for a PCF8574A), driven
// in 4-bit mode. A full screen is 34 HD44780 writes of ~0.5 ms each on a 100 kHz bus, far too long
// for one loop pass, so the driver keeps a copy of what the display shows and writes one changed
// character (or one cursor move) per service() call: the loop never waits on the LCD.
// Portable (queues transfers through twi.h, time passed in).
#include <stdint.h>

#include "hal_avr/twi_engine.h"

namespace rover {
namespace hal {

/// PCF8574 pins of the backpack.
constexpr uint8_t kLcdRs = 0x01;
constexpr uint8_t kLcdRw = 0x02;
constexpr uint8_t kLcdEnable = 0x04;
constexpr uint8_t kLcdBacklight = 0x08;

/// Expander writes for one 4-bit transfer: data with E low (setup), E high, E low (the HD44780
/// latches on the falling edge). Writes 3 bytes to out.
void lcd_encode_nibble(uint8_t nibble, bool rs, bool backlight, uint8_t* out);
/// Expander writes for one HD44780 byte (high nibble, then low nibble; the low nibble's data may
/// change together with E rising, since only RS needs setup before E rises). Writes 5 bytes to out.
void lcd_encode_byte(uint8_t value, bool rs, bool backlight, uint8_t* out);

/// Columns and rows of the display.
constexpr uint8_t kLcdCols = 16;
constexpr uint8_t kLcdRows = 2;

struct LcdParams {
  /// 7-bit address; 0 = probe 0x27, 0x3F, then 0x20..0x26 and 0x38..0x3E.
  uint8_t address{0};
  bool backlight{true};
  /// Power-on wait before the first command (HD44780: 40 ms after Vcc reaches 4.5 V) [us].
  uint32_t power_on_us{50000};
  /// Wait before probing again when no backpack answered, or after a failed write [us].
  uint32_t retry_us{2000000};
};

class LcdPcf8574 {
 public:
  explicit LcdPcf8574(const LcdParams& params = LcdParams()) : _params(params) {}

  /// Start probing and initialising at now_us [us].
  void begin(uint32_t now_us);
  /// Text to show; each line up to kLcdCols characters (shorter lines are padded with spaces,
  /// bytes outside 0x20..0x7E shown as '?'). Only changed characters are written.
  void set_text(const char* line1, const char* line2);
  /// Advance: at most one I2C transfer per call.
  void service(uint32_t now_us);

  /// Initialised and answering.
  bool ready() const { return _state == State::kRunning; }
  /// A backpack answered at some point (0 = none found yet).
  uint8_t address() const { return _address; }
  /// The display shows the text of the last set_text().
  bool up_to_date() const;
  /// Probes that found nothing, and writes that failed.
  uint16_t failures() const { return _failures; }
  /// What the display shows (row 0 or 1), for tests.
  const char* shown(uint8_t row) const { return _shown[row < kLcdRows ? row : 0]; }

 private:
  enum class State : uint8_t { kOff, kProbe, kBackoff, kInit, kRunning };
  enum class Io : uint8_t { kNone, kQueued, kUnqueued };
  void start(uint8_t tx_len);
  void on_done(uint32_t now_us);
  void on_idle(uint32_t now_us);
  bool next_cell(uint8_t* row, uint8_t* col) const;

  LcdParams _params;
  State _state{State::kOff};
  Io _io{Io::kNone};
  TwiTransfer _xfer;
  uint8_t _tx[5]{};
  uint8_t _address{0};
  uint8_t _probe_index{0};
  uint8_t _step{0};
  uint32_t _begin_us{0};
  uint32_t _wait_until_us{0};
  uint16_t _failures{0};
  // Cursor after the last write; col == kLcdCols means unknown (past the visible line).
  uint8_t _cur_row{0};
  uint8_t _cur_col{kLcdCols};
  // The write in flight: a cursor move or a character at (_w_row, _w_col).
  bool _w_is_char{false};
  uint8_t _w_row{0};
  uint8_t _w_col{0};
  char _w_char{' '};
  char _want[kLcdRows][kLcdCols]{};
  char _shown[kLcdRows][kLcdCols + 1]{};
};

}  // namespace hal
}  // namespace rover
