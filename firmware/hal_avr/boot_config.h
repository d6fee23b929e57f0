// SPDX-License-Identifier: MIT
#pragma once
// Which BoardConfig a board boots with: the EEPROM image when it is valid (app::decode_config),
// else BoardConfig's defaults with the ROVER_DEFAULT_COMMANDS lines of rover_config.h applied.
// Portable: the EEPROM bytes are passed in.
#include <stddef.h>
#include <stdint.h>

#include "rover/app/board_config.h"

namespace rover {
namespace hal {

/// Apply each '\n'-separated command line of text to *config (app::apply_command); returns the
/// number of lines that failed (each failed line leaves *config as it was).
uint8_t apply_command_lines(const char* text, app::BoardConfig* config);

/// Where the boot configuration came from.
struct BootStatus {
  /// Outcome of decoding the EEPROM image (kOk: the stored configuration is used).
  app::ConfigStatus stored;
  /// Default command lines that failed (only when the defaults were used).
  uint8_t bad_default_lines;
};

/// Write the configuration to boot with into *out: the EEPROM image (eeprom, len bytes) when it
/// decodes, else BoardConfig's defaults with default_commands applied.
BootStatus boot_config(const uint8_t* eeprom, size_t len, const char* default_commands, app::BoardConfig* out);

}  // namespace hal
}  // namespace rover
