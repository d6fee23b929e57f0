// SPDX-License-Identifier: MIT
#pragma once
// The HAL's own settings, stored in EEPROM next to the core's BoardConfig image (which has no
// field for them): the board link transport. Image: 'H' 'L', version, transport, reserved 0,
// CRC-8 of the first five bytes (rover/util/crc8.h), so a blank EEPROM (0xFF) reads as "defaults".
#include <stddef.h>
#include <stdint.h>

#include "hal_avr/rover_config.h"

namespace rover {
namespace hal {

/// Board link transport.
enum class LinkTransport : uint8_t { kI2c = ROVER_LINK_I2C, kUart = ROVER_LINK_UART };

/// "i2c" / "uart" ("i2c" for a value outside the enum); the firmware prints the flash twin.
const char* link_transport_name(LinkTransport t);
const char* link_transport_name_flash(LinkTransport t);
/// Parse a link_transport_name() (case-insensitive) of len characters; false on anything else.
bool parse_link_transport(const char* word, size_t len, LinkTransport* out);

struct HalSettings {
  LinkTransport link{static_cast<LinkTransport>(ROVER_LINK_DEFAULT)};
};

constexpr uint8_t kHalSettingsVersion = 1;
constexpr size_t kHalSettingsSize = 6;

/// Image into buf; kHalSettingsSize, or 0 when capacity is too small.
size_t encode_hal_settings(const HalSettings& s, uint8_t* buf, size_t capacity);
/// Read an image; false (and *out untouched) when it is not a valid one.
bool decode_hal_settings(const uint8_t* buf, size_t len, HalSettings* out);

}  // namespace hal
}  // namespace rover
