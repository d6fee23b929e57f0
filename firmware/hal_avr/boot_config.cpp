// SPDX-License-Identifier: MIT
#include "hal_avr/boot_config.h"

#include "rover/util/flash.h"

namespace rover {
namespace hal {

uint8_t apply_command_lines(const char* text, app::BoardConfig* config) {
  uint8_t failed = 0;
  if (text == nullptr) return 0;
  const char* line = text;
  for (;;) {
    const char* end = line;
    while (*end != '\0' && *end != '\n') ++end;
    const app::CommandResult r = app::apply_command(line, static_cast<size_t>(end - line), config);
    if (r != app::CommandResult::kOk && r != app::CommandResult::kEmpty && failed < 255u) ++failed;
    if (*end == '\0') break;
    line = end + 1;
  }
  return failed;
}

BootStatus boot_config(const uint8_t* eeprom, size_t len, const char* default_commands, app::BoardConfig* out) {
  BootStatus b;
  b.stored = app::decode_config(eeprom, len, out);
  b.bad_default_lines = 0;
  if (b.stored != app::ConfigStatus::kOk) {
    *out = util::flash_default<app::BoardConfig>();
    b.bad_default_lines = apply_command_lines(default_commands, out);
  }
  return b;
}

}  // namespace hal
}  // namespace rover
