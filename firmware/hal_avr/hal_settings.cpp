// SPDX-License-Identifier: MIT
#include "hal_avr/hal_settings.h"

#include "rover/util/crc8.h"
#include "rover/util/flash.h"

namespace rover {
namespace hal {

namespace {
char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
// The len characters of word equal the flash string name, case-insensitively.
bool equals(const char* word, size_t len, const char* name_flash) {
  size_t i = 0;
  for (; i < len && util::flash_char(name_flash + i) != '\0'; ++i) {
    if (lower(word[i]) != util::flash_char(name_flash + i)) return false;
  }
  return i == len && util::flash_char(name_flash + i) == '\0';
}
}  // namespace

#define ROVER_LINK_TRANSPORT_NAMES(X) X(LinkTransport::kI2c, "i2c") X(LinkTransport::kUart, "uart")
ROVER_NAME_FUNCTIONS(link_transport_name, LinkTransport, ROVER_LINK_TRANSPORT_NAMES, "i2c")

bool parse_link_transport(const char* word, size_t len, LinkTransport* out) {
  for (uint8_t v = 0; v <= static_cast<uint8_t>(LinkTransport::kUart); ++v) {
    const LinkTransport t = static_cast<LinkTransport>(v);
    if (equals(word, len, link_transport_name_flash(t))) {
      *out = t;
      return true;
    }
  }
  return false;
}

size_t encode_hal_settings(const HalSettings& s, uint8_t* buf, size_t capacity) {
  if (buf == nullptr || capacity < kHalSettingsSize) return 0;
  buf[0] = 'H';
  buf[1] = 'L';
  buf[2] = kHalSettingsVersion;
  buf[3] = static_cast<uint8_t>(s.link);
  buf[4] = 0;
  buf[5] = util::crc8(buf, 5);
  return kHalSettingsSize;
}

bool decode_hal_settings(const uint8_t* buf, size_t len, HalSettings* out) {
  if (buf == nullptr || len != kHalSettingsSize) return false;
  if (buf[0] != 'H' || buf[1] != 'L' || buf[2] != kHalSettingsVersion) return false;
  if (util::crc8(buf, 5) != buf[5]) return false;
  if (buf[3] > static_cast<uint8_t>(LinkTransport::kUart) || buf[4] != 0) return false;
  out->link = static_cast<LinkTransport>(buf[3]);
  return true;
}

}  // namespace hal
}  // namespace rover
