// SPDX-License-Identifier: MIT
#pragma once
// Everything the motor board sketch touches: the motor shield (put into its safe state before
// anything else at boot, so a watchdog reset stops the motors), the link to the sensor board and
// the console. The LCD hangs on the sensor board, the I2C master, which shows the status frame with
// the same app::format_lcd(); the motor board is a slave on that bus and masters nothing
// (MotorOutputs::lcd_line1/2 are therefore not shown here: RAM is scarcer than a second display).
#include <stdint.h>

#include "hal_avr/board_link.h"
#include "hal_avr/console.h"
#include "hal_avr/hal_settings.h"
#include "rover/app/motor_board.h"

namespace rover {
namespace hal {

class MotorHal {
 public:
  /// setup(): motors released (first of all), console, EEPROM configuration, the board itself (a
  /// static object), link (publishing the board's first status frame), watchdog. Returns the board.
  app::MotorBoard* begin();
  /// Frames received since the last call into *in (in->clear() after the tick).
  void read(uint32_t now_us, app::MotorInputs* in);
  /// Drive the motors, publish the status frame; the tick's events go to the console at the start
  /// of the next read() (the same lines, but not in the pass of a control step: the longest one).
  void write(uint32_t now_us, const app::MotorOutputs& out);
  void print_status() const;

 private:
  void print_events();

  app::MotorBoard* _board{nullptr};
  HalSettings _settings{};
  MotorLink _link;
  Console _console;
  /// The last tick's events, not printed yet: in the board's outputs, which stay valid until its
  /// next tick() or configure(), and read() prints them before either.
  const app::MotorEvents* _events{nullptr};
  uint32_t _loops{0};
};

}  // namespace hal
}  // namespace rover
