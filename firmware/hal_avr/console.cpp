// SPDX-License-Identifier: MIT
#include "hal_avr/console.h"

#include <Arduino.h>
#include <avr/eeprom.h>
#include <avr/pgmspace.h>
#include <string.h>

#include "hal_avr/console_port.h"
#include "hal_avr/progmem.h"
#include "hal_avr/rover_config.h"
#include "hal_avr/system.h"

namespace rover {
namespace hal {

namespace {

constexpr int kLogBytesPerPass = 16;
const char* g_log = nullptr;
uint16_t g_log_len = 0;
uint16_t g_log_pos = 0;
uint32_t g_log_dropped = 0;

void log_flush_blocking() {
  while (g_log != nullptr) {
    serial_log_service();
    watchdog_feed();
  }
}

// The first word of the line is `word` (a flash string, lower case), case-insensitively.
bool word_is(const char* line, size_t len, const char* word_P) {
  size_t i = 0;
  while (i < len && (line[i] == ' ' || line[i] == '\t')) ++i;
  for (;; ++word_P, ++i) {
    const char w = static_cast<char>(pgm_read_byte(word_P));
    if (w == '\0') break;
    if (i >= len) return false;
    char c = line[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != w) return false;
  }
  return i == len || line[i] == ' ' || line[i] == '\t';
}

// The argument after the first word (trimmed), as start + length.
const char* second_word(const char* line, size_t len, size_t* out_len) {
  size_t i = 0;
  while (i < len && (line[i] == ' ' || line[i] == '\t')) ++i;
  while (i < len && line[i] != ' ' && line[i] != '\t') ++i;
  while (i < len && (line[i] == ' ' || line[i] == '\t')) ++i;
  size_t j = i;
  while (j < len && line[j] != ' ' && line[j] != '\t') ++j;
  size_t k = j;
  while (k < len && (line[k] == ' ' || line[k] == '\t')) ++k;
  *out_len = k == len ? j - i : 0;  // 0 also for extra words
  return line + i;
}

void print_fixed3(float v) { console_port.print(static_cast<double>(v), 3); }

}  // namespace

// ---- EEPROM ---------------------------------------------------------------------------------------

BootStatus load_boot_config(app::BoardConfig* out) {
  uint8_t image[app::kConfigSize];
  eeprom_read_block(image, reinterpret_cast<const void*>(config::kEepromConfigAddress), sizeof image);
  return boot_config(image, sizeof image, ROVER_DEFAULT_COMMANDS, out);
}

// Byte by byte, feeding the watchdog: an EEPROM byte write takes 3.4 ms, a whole image > 100 ms,
// which is longer than the motor board's watchdog. Unchanged bytes are not rewritten (wear).
void eeprom_store(uint16_t address, const uint8_t* data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    watchdog_feed();
    eeprom_update_byte(reinterpret_cast<uint8_t*>(address + i), data[i]);
  }
  eeprom_busy_wait();
  watchdog_feed();
}

bool save_board_config(const app::BoardConfig& c) {
  uint8_t image[app::kConfigSize];
  if (app::encode_config(c, image, sizeof image) != sizeof image) return false;
  eeprom_store(config::kEepromConfigAddress, image, sizeof image);
  return true;
}

HalSettings load_hal_settings(bool* stored) {
  uint8_t image[kHalSettingsSize];
  eeprom_read_block(image, reinterpret_cast<const void*>(config::kEepromHalAddress), sizeof image);
  HalSettings s;
  const bool ok = decode_hal_settings(image, sizeof image, &s);
  if (stored != nullptr) *stored = ok;
  return s;
}

void save_hal_settings(const HalSettings& settings) {
  uint8_t image[kHalSettingsSize];
  encode_hal_settings(settings, image, sizeof image);
  eeprom_store(config::kEepromHalAddress, image, sizeof image);
}

// ---- output ---------------------------------------------------------------------------------------

void console_begin() { console_port.begin(config::kConsoleBaud); }

void console_print_boot(const __FlashStringHelper* board, const BootStatus& boot, bool hal_stored) {
  console_line();
  console_port.print(F("megarover "));
  console_port.print(board);
  console_port.print(F(" reset "));
  console_port.print(reset_cause_name(reset_flags()));
  console_port.print(F(" static_ram "));
  console_port.println(static_ram_bytes());
  console_line();
  console_port.print(F("eeprom config "));
  console_port.print(flash_text(app::config_status_name_flash(boot.stored)));
  console_port.print(F(" hal "));
  console_port.println(hal_stored ? F("ok") : F("defaults"));
  if (boot.bad_default_lines > 0) {
    console_line();
    console_port.print(F("warning ROVER_DEFAULT_COMMANDS lines failed: "));
    console_port.println(boot.bad_default_lines);
  }
}

void console_line() {
  log_flush_blocking();
  console_port.print(F("# "));
}

void console_print_counter(const __FlashStringHelper* name, uint32_t value) {
  console_port.print(' ');
  console_port.print(name);
  console_port.print(value);
}

void console_print_e7(int32_t v) {
  if (v < 0) console_port.print('-');
  const uint32_t a = v < 0 ? static_cast<uint32_t>(-(v + 1)) + 1u : static_cast<uint32_t>(v);
  console_port.print(a / 10000000u);
  console_port.print('.');
  char digits[8];
  uint32_t frac = a % 10000000u;
  for (int8_t i = 6; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + frac % 10u);
    frac /= 10u;
  }
  digits[7] = '\0';
  console_port.print(digits);
}

void console_config_applied(const app::BoardConfig& c, const HalSettings& hal) {
  const bool saved = save_board_config(c);
  console_line();
  console_port.println(saved ? F("saved") : F("not saved: invalid configuration"));
  console_print_config(c, hal);
}

void console_print_config(const app::BoardConfig& c, const HalSettings& hal) {
  console_line();
  console_port.print(F("config mode "));
  console_port.print(flash_text(app::mode_name_flash(c.mode)));
  console_port.print(F(" observer "));
  console_port.print(flash_text(app::observer_name_flash(c.observer)));
  console_port.print(F(" guidance "));
  console_port.print(flash_text(app::variant_name_flash(c.guidance)));
  console_port.print(F(" speed "));
  console_port.print(flash_text(app::variant_name_flash(c.speed)));
  console_port.print(F(" heading "));
  console_port.print(flash_text(app::variant_name_flash(c.heading)));
  console_port.print(F(" estimator "));
  console_port.print(flash_text(app::variant_name_flash(c.estimator)));
  console_port.print(F(" control "));
  console_port.print(flash_text(app::variant_name_flash(c.control)));
  console_port.print(F(" env "));
  console_port.print(flash_text(app::environment_name_flash(c.environment)));
  if (c.target_kind == app::TargetKind::kGps) {
    console_port.print(F(" target gps "));
    console_print_e7(c.target_lat_e7);
    console_port.print(' ');
    console_print_e7(c.target_lon_e7);
  } else {
    console_port.print(F(" target "));
    print_fixed3(c.target_x_m);
    console_port.print(' ');
    print_fixed3(c.target_y_m);
  }
  console_port.print(F(" origin "));
  console_print_e7(c.origin_lat_e7);
  console_port.print(' ');
  console_print_e7(c.origin_lon_e7);
  console_port.print(F(" link "));
  console_port.println(flash_text(link_transport_name_flash(hal.link)));
}

bool serial_log_offer(const char* text, uint16_t len) {
  if (g_log != nullptr) {
    ++g_log_dropped;
    return false;
  }
  if (text == nullptr || len == 0) return true;
  g_log = text;
  g_log_len = len;
  g_log_pos = 0;
  return true;
}

void serial_log_service() {
  if (g_log == nullptr) return;
  // A few bytes per loop pass keep every pass short; the loop passes far more often than the
  // UART drains 16 bytes (1.4 ms at 115200 baud).
  int room = console_port.availableForWrite();
  if (room > kLogBytesPerPass) room = kLogBytesPerPass;
  while (room > 0 && g_log_pos < g_log_len) {
    console_port.write(static_cast<uint8_t>(g_log[g_log_pos++]));
    --room;
  }
  if (g_log_pos >= g_log_len) g_log = nullptr;
}

uint32_t serial_log_dropped() { return g_log_dropped; }

// ---- input ----------------------------------------------------------------------------------------

bool Console::poll() {
  bool complete = false;
  while (!complete && console_port.available() > 0) complete = _editor.push(static_cast<char>(console_port.read()));
  return complete;
}

ConsoleEvent Console::handle(app::BoardConfig* config, HalSettings* hal) {
  if (_editor.overflowed()) {
    console_line();
    console_port.println(F("error line_too_long"));
    return ConsoleEvent::kNone;
  }
  const char* line = _editor.line();
  const size_t len = _editor.length();
  if (word_is(line, len, PSTR("show"))) {
    console_print_config(*config, *hal);
    return ConsoleEvent::kNone;
  }
  if (word_is(line, len, PSTR("status"))) return ConsoleEvent::kStatus;
  if (word_is(line, len, PSTR("reboot"))) {
    console_line();
    console_port.println(F("rebooting"));
    console_port.flush();
    reboot();
  }
  if (word_is(line, len, PSTR("help"))) {
    console_line();
    console_port.println(
        F("commands: mode target|line; observer dr|kf|ekf|locator; guidance|speed|heading|estimator|"
          "control default|seed; variants default|seed; env indoor|outdoor; target X Y; target gps LAT LON; "
          "origin LAT LON; defaults; show; status; link i2c|uart; reboot"));
    return ConsoleEvent::kNone;
  }
  if (word_is(line, len, PSTR("link"))) {
    size_t n = 0;
    const char* arg = second_word(line, len, &n);
    LinkTransport t;
    console_line();
    if (n == 0 || !parse_link_transport(arg, n, &t)) {
      console_port.println(F("error bad_argument (link i2c|uart)"));
      return ConsoleEvent::kNone;
    }
    hal->link = t;
    save_hal_settings(*hal);
    console_port.print(F("ok link "));
    console_port.print(flash_text(link_transport_name_flash(t)));
    console_port.println(F(" saved: reboot to apply"));
    return ConsoleEvent::kNone;
  }
  app::BoardConfig c = *config;
  const app::CommandResult r = app::apply_command(line, len, &c);
  if (r == app::CommandResult::kEmpty) return ConsoleEvent::kNone;
  console_line();
  if (r != app::CommandResult::kOk) {
    console_port.print(F("error "));
    console_port.println(flash_text(app::command_result_name_flash(r)));
    return ConsoleEvent::kNone;
  }
  *config = c;
  console_port.println(F("ok"));
  return ConsoleEvent::kConfigChanged;
}

}  // namespace hal
}  // namespace rover
