// SPDX-License-Identifier: MIT
#include "hal_avr/system.h"

#include <Arduino.h>
#include <avr/interrupt.h>
#include <avr/wdt.h>

extern uint8_t __heap_start;  // end of .bss and .noinit (linker)
extern uint8_t __data_start;

namespace {
uint8_t g_reset_flags __attribute__((section(".noinit")));
}

// Runs before main, once the stack pointer and r1 are set up (.init2) and before .data/.bss are
// initialised (.init4). Needs no stack: it must not call anything.
extern "C" void rover_early_init(void) __attribute__((naked, used, section(".init3")));
extern "C" void rover_early_init(void) {
  g_reset_flags = MCUSR;
  MCUSR = 0;
  // After a watchdog reset the watchdog stays on at its shortest timeout: turn it off until setup()
  // has put the board into its safe state and enables it again.
  wdt_disable();
  // Paint from the end of static data to the top of RAM (nothing is on the stack yet).
  uint8_t* p = &__heap_start;
  while (p <= reinterpret_cast<uint8_t*>(RAMEND)) *p++ = rover::hal::kStackPaint;
}

namespace rover {
namespace hal {

uint8_t reset_flags() { return g_reset_flags; }

const __FlashStringHelper* reset_cause_name(uint8_t flags) {
  if (flags & _BV(WDRF)) return F("watchdog");
  if (flags & _BV(BORF)) return F("brown-out");
  if (flags & _BV(EXTRF)) return F("external");
  if (flags & _BV(PORF)) return F("power-on");
  if (flags & _BV(JTRF)) return F("jtag");
  return F("unknown");
}

bool reset_by_watchdog() { return (g_reset_flags & _BV(WDRF)) != 0; }

void watchdog_enable(uint16_t timeout_ms) {
  uint8_t code = WDTO_15MS;
  if (timeout_ms >= 2000)
    code = WDTO_2S;
  else if (timeout_ms >= 1000)
    code = WDTO_1S;
  else if (timeout_ms >= 500)
    code = WDTO_500MS;
  else if (timeout_ms >= 250)
    code = WDTO_250MS;
  else if (timeout_ms >= 120)
    code = WDTO_120MS;
  else if (timeout_ms >= 60)
    code = WDTO_60MS;
  else if (timeout_ms >= 30)
    code = WDTO_30MS;
  wdt_enable(code);
}

void watchdog_feed() { wdt_reset(); }

void reboot() {
  wdt_enable(WDTO_15MS);
  for (;;) {
  }
}

uint16_t stack_free_min_bytes() {
  const uint8_t* p = &__heap_start;
  uint16_t n = 0;
  while (p <= reinterpret_cast<const uint8_t*>(RAMEND) && *p == kStackPaint) {
    ++p;
    ++n;
  }
  return n;
}

uint16_t stack_free_now_bytes() {
  const uint16_t sp = static_cast<uint16_t>(SP);
  const uint16_t end = static_cast<uint16_t>(reinterpret_cast<uintptr_t>(&__heap_start));
  return sp > end ? static_cast<uint16_t>(sp - end) : 0;
}

uint16_t static_ram_bytes() {
  return static_cast<uint16_t>(reinterpret_cast<uintptr_t>(&__heap_start) - reinterpret_cast<uintptr_t>(&__data_start));
}

}  // namespace hal
}  // namespace rover
