// SPDX-License-Identifier: MIT
#pragma once
// Build-time defaults of the two sketches, in one place. Nothing here needs editing to change the
// robot's mode: the modes are rover::app::BoardConfig (firmware/core/src/rover/app/board_config.h
// holds their defaults), chosen at run time by a serial command line and kept in EEPROM. This header
// only says what a board with a blank (or invalid) EEPROM starts with, and the HAL's own settings.
// Any ROVER_* macro may be overridden from the build: make -C firmware/avr EXTRA_DEFS='-DROVER_...'.
// Portable (no avr/ headers): the host tests include it.
#include <stdint.h>

/// Board link transports (docs/protocol.md): I2C (sensor board master, motor board slave at 0x08)
/// or the UART variant (0x00-delimited COBS packets on Serial2, 115200 8N1, TX/RX crossed).
#define ROVER_LINK_I2C 0
#define ROVER_LINK_UART 1
/// Transport used when the EEPROM holds no HAL settings ("link i2c|uart" changes it at run time).
#ifndef ROVER_LINK_DEFAULT
#define ROVER_LINK_DEFAULT ROVER_LINK_I2C
#endif

/// Command lines applied, in order, to BoardConfig's defaults when the EEPROM holds no valid
/// configuration: THE place to change the default mode without touching code paths, e.g.
///   #define ROVER_DEFAULT_COMMANDS "mode line\nobserver ekf\n"
/// Same syntax as the serial command line (rover::app::apply_command); empty = BoardConfig{}.
#ifndef ROVER_DEFAULT_COMMANDS
#define ROVER_DEFAULT_COMMANDS ""
#endif

namespace rover {
namespace hal {
namespace config {

/// USB serial port (console, and the sensor board's CSV log stream) [baud].
constexpr uint32_t kConsoleBaud = 115200;
/// GPS receiver on Serial1 (NEO-6M default) [baud].
constexpr uint32_t kGpsBaud = 9600;
/// UART link on Serial2 (docs/protocol.md) [baud].
constexpr uint32_t kLinkUartBaud = 115200;
/// I2C clock of both boards (docs/protocol.md: 100 kHz for margin against motor noise) [Hz].
constexpr uint32_t kI2cClockHz = 100000;

/// Watchdog timeouts [ms] (one of 15, 30, 60, 120, 250, 500, 1000, 2000). The motor board's is
/// short: a hung loop would keep the last PWM on the motors until the reset. The sensor board's
/// allows an SD card's longest sector write (the motor board's failsafe brakes after 100 ms anyway).
constexpr uint16_t kMotorWatchdogMs = 120;
constexpr uint16_t kSensorWatchdogMs = 500;

/// Sensor board: gyro read period (100 Hz) and compass read period (15 Hz) [us].
constexpr uint32_t kGyroPeriodUs = 10000;
constexpr uint32_t kCompassPeriodUs = 66667;
/// Sensor board: LCD text refresh period [us] (rover::app::MotorBoardParams::lcd_period_us).
constexpr uint32_t kLcdPeriodUs = 250000;
/// Sensor board: no valid status frame for this long shows "NO MOTOR LINK" on the LCD [us].
constexpr uint32_t kLcdLinkLostUs = 500000;

/// Motor shield: bit m set = channel M(m+1) on the left side; bit m of the invert mask = that
/// channel's motor is wired so that A-high turns its wheel backward.
constexpr uint8_t kShieldLeftMask = 0x03;
constexpr uint8_t kShieldInvertMask = 0x00;

/// EEPROM layout: the core's BoardConfig image (app::kConfigSize bytes) and the HAL settings.
constexpr uint16_t kEepromConfigAddress = 0;
constexpr uint16_t kEepromHalAddress = 64;

}  // namespace config
}  // namespace hal
}  // namespace rover
