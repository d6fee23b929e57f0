// SPDX-License-Identifier: MIT
#pragma once
// Board-level services of both sketches: reset cause, watchdog, stack painting, timing markers.
//
// Stack painting: before main() (section .init3, after the stack pointer is set and before .data
// and .bss are initialised) every byte from __heap_start (the end of .bss/.noinit; there is no heap)
// up to RAMEND is filled with kStackPaint. The stack grows down from RAMEND, so the untouched paint
// left above __heap_start is the stack's minimum headroom since reset: stack_free_min_bytes()
// counts it, and so can the simavr harness by reading RAM.
//
// Timing markers (the contract with the simavr harness, /tmp/team/FIRMWARE.md): GPIOR0 bit 0 is
// set for the whole of loop(), bit 1 around the board's tick() (MotorBoard control step /
// SensorBoard tick). GPIOR0 is I/O address 0x1E (data space 0x3E); sbi/cbi make each mark one
// 2-cycle instruction.
#include <avr/io.h>
#include <stdint.h>

class __FlashStringHelper;

/// Start / end of loop() and of tick(), for cycle measurements in simavr.
#define ROVER_MARK_LOOP_BEGIN() (GPIOR0 |= _BV(0))
#define ROVER_MARK_LOOP_END() (GPIOR0 &= static_cast<uint8_t>(~_BV(0)))
#define ROVER_MARK_STEP_BEGIN() (GPIOR0 |= _BV(1))
#define ROVER_MARK_STEP_END() (GPIOR0 &= static_cast<uint8_t>(~_BV(1)))

namespace rover {
namespace hal {

/// Paint byte of the unused stack.
constexpr uint8_t kStackPaint = 0xAA;

/// MCUSR at reset (saved and cleared before main): bits PORF, EXTRF, BORF, WDRF, JTRF.
uint8_t reset_flags();
/// "watchdog", "brown-out", "external", "power-on", "jtag" or "unknown" (the bootloader may
/// have cleared MCUSR).
const __FlashStringHelper* reset_cause_name(uint8_t flags);
/// True when the last reset came from the watchdog (a hung driver).
bool reset_by_watchdog();

/// Enable the watchdog with the timeout nearest below timeout_ms (15 ms .. 2 s).
void watchdog_enable(uint16_t timeout_ms);
/// Feed it (once per loop pass, and in long setup steps).
void watchdog_feed();
/// Reset the board now through the watchdog (15 ms).
[[noreturn]] void reboot();

/// Painted bytes never reached by the stack since reset [bytes].
uint16_t stack_free_min_bytes();
/// Bytes between the end of static data and the current stack pointer [bytes].
uint16_t stack_free_now_bytes();
/// Static RAM in use (.data + .bss + .noinit) [bytes].
uint16_t static_ram_bytes();

}  // namespace hal
}  // namespace rover
