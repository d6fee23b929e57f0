// SPDX-License-Identifier: MIT
#pragma once
// The USB serial port of both boards (Serial, 115200 8N1): a command line that changes the run's
// configuration and keeps it in EEPROM, and (sensor board) the CSV log stream.
//   Commands: every rover::app::apply_command line (mode, observer, guidance, speed, heading,
//   estimator, control, variants, env, target, origin, defaults) -> applied at once and saved;
//   plus "show" (configuration), "status" (drivers, link, stack), "link i2c|uart" (saved; takes
//   effect after a reboot), "reboot", "help".
// Every line the firmware prints that is not a log row starts with "# ", so log tools can tell
// them apart, and it is never printed inside a log row: a console line waits for the row in
// progress to finish. Log rows go out only as fast as the UART drains (availableForWrite), so
// the loop never blocks on them; a row offered while the previous one is still being sent is
// dropped whole and counted (a CSV file must not get half a row).
#include <stddef.h>
#include <stdint.h>

#include "hal_avr/boot_config.h"

class __FlashStringHelper;

#include "hal_avr/hal_settings.h"
#include "hal_avr/line_editor.h"
#include "rover/app/board_config.h"

namespace rover {
namespace hal {

// ---- EEPROM ---------------------------------------------------------------------------------------

/// The configuration to boot with (EEPROM image, else defaults + ROVER_DEFAULT_COMMANDS) into *out.
BootStatus load_boot_config(app::BoardConfig* out);
/// Print the boot messages shared by both boards ("# megarover <board> reset ...", EEPROM state).
void console_print_boot(const __FlashStringHelper* board, const BootStatus& boot, bool hal_stored);
/// Store the configuration; false when it is not valid (nothing written).
bool save_board_config(const app::BoardConfig& config);
/// HAL settings from EEPROM; *stored = false (and defaults) when absent or invalid.
HalSettings load_hal_settings(bool* stored);
void save_hal_settings(const HalSettings& settings);

// ---- output ---------------------------------------------------------------------------------------

/// Serial.begin at config::kConsoleBaud.
void console_begin();
/// Start a console line: waits for a log row in progress, then prints "# ".
void console_line();
/// Print " name value" (name a flash string such as F("loops ")), for status lines.
void console_print_counter(const __FlashStringHelper* name, uint32_t value);
/// Print a value of 1e-7 degrees as degrees with 7 decimals.
void console_print_e7(int32_t value_e7);
/// Print the configuration as one "# config ..." line.
void console_print_config(const app::BoardConfig& config, const HalSettings& hal);
/// After the board took a changed configuration (ConsoleEvent::kConfigChanged): store it in EEPROM
/// (~0.1 s, blocking, watchdog fed; the board has just restarted its run anyway) and print it.
void console_config_applied(const app::BoardConfig& config, const HalSettings& hal);

/// Offer one log row (text, len bytes); false when the previous row is still being sent.
bool serial_log_offer(const char* text, uint16_t len);
/// Send what the UART has room for (every loop pass).
void serial_log_service();
/// Rows dropped because the previous one was still being sent.
uint32_t serial_log_dropped();

// ---- input ----------------------------------------------------------------------------------------

/// What a received line asked for (beyond what Console::service did itself).
enum class ConsoleEvent : uint8_t {
  kNone = 0,
  kConfigChanged = 1,  ///< *config was changed: reconfigure the board, then console_config_applied()
  kStatus = 2,         ///< print the board's status
};

class Console {
 public:
  /// Take the bytes received (every loop pass; stops at the end of a line, the rest waits in the
  /// UART buffer): true when a command line is complete, for handle(). Needs no configuration, so
  /// that a pass without a command line copies none.
  bool poll();
  /// Carry out the line poll() completed; *config is the board's configuration, changed in place
  /// for kConfigChanged.
  ConsoleEvent handle(app::BoardConfig* config, HalSettings* hal);

 private:
  LineEditor _editor;
};

}  // namespace hal
}  // namespace rover
