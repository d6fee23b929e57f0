// SPDX-License-Identifier: MIT
#include "hal_avr/motor_hal.h"

#include <Arduino.h>

#include <new>

#include "hal_avr/board_pins.h"
#include "hal_avr/boot_config.h"
#include "hal_avr/console_port.h"
#include "hal_avr/motor_shield.h"
#include "hal_avr/progmem.h"
#include "hal_avr/rover_config.h"
#include "hal_avr/system.h"
#include "hal_avr/twi.h"

namespace rover {
namespace hal {

namespace {
static_assert(config::kShieldLeftMask == ((1u << (pins::kLeftMotorA - 1)) | (1u << (pins::kLeftMotorB - 1))),
              "board_pins.h kLeftMotorA/B and rover_config.h kShieldLeftMask name the same channels");

union BoardStorage {
  BoardStorage() {}
  app::MotorBoard board;
} g_board_storage;

void print_event(const __FlashStringHelper* name) {
  console_line();
  console_port.print(F("event "));
  console_port.println(name);
}
}  // namespace

app::MotorBoard* MotorHal::begin() {
  ShieldLayout layout;
  layout.left_mask = config::kShieldLeftMask;
  layout.invert_mask = config::kShieldInvertMask;
  shield_begin(layout);  // motors coast from here on, whatever the reset was

  console_begin();
  FlashDefault<app::BoardConfig> config;
  const BootStatus boot = load_boot_config(&config.get());
  bool stored = false;
  _settings = load_hal_settings(&stored);
  console_print_boot(F("motor_board"), boot, stored);
  console_print_config(config.get(), _settings);

  FlashDefault<app::MotorBoardParams> params;
  // Built once, here, in static storage (placement new: a function-local static would add an
  // 8-byte guard); it starts in the failsafe (braking) until sensor frames arrive.
  _board = new (&g_board_storage.board) app::MotorBoard(config.get(), params.get());

  _link.begin(_settings.link);
  const app::MotorOutputs& out = _board->outputs();
  _link.publish_status(out.status_frame, out.status_frame_size);
  console_line();
  console_port.print(F("link "));
  console_port.println(flash_text(link_transport_name_flash(_settings.link)));
  watchdog_enable(config::kMotorWatchdogMs);
  return _board;
}

void MotorHal::read(uint32_t now_us, app::MotorInputs* in) {
  watchdog_feed();
  ++_loops;
  print_events();
  if (_link.transport() == LinkTransport::kI2c) twi_poll(now_us);  // slave stall watch
  _link.service(now_us, in);
  if (_board == nullptr) return;
  if (!_console.poll()) return;
  app::BoardConfig c = _board->config();
  const ConsoleEvent ev = _console.handle(&c, &_settings);
  if (ev == ConsoleEvent::kConfigChanged) {
    _board->configure(c);  // a new run: failsafe, both sides braking until frames resume
    const app::MotorOutputs& out = _board->outputs();
    shield_write(out.left, out.right);
    console_config_applied(c, _settings);
  }
  if (ev == ConsoleEvent::kStatus) print_status();
}

void MotorHal::write(uint32_t /*now_us*/, const app::MotorOutputs& out) {
  shield_write(out.left, out.right);
  if (out.status_fresh) _link.publish_status(out.status_frame, out.status_frame_size);
  _events = &out.events;
}

void MotorHal::print_events() {
  if (_events == nullptr) return;
  const app::MotorEvents& e = *_events;
  _events = nullptr;
  if (e.failsafe_entered) print_event(F("failsafe_entered"));
  if (e.failsafe_left) print_event(F("failsafe_left"));
  if (e.escape_started) print_event(F("escape_started"));
  if (e.line_lost) print_event(F("line_lost"));
  if (e.target_reached) print_event(F("target_reached"));
}

void MotorHal::print_status() const {
  console_line();
  console_port.print(F("status motor_board"));
  console_print_counter(F("loops "), _loops);
  console_print_counter(F("stack_free_min "), stack_free_min_bytes());
  if (_board != nullptr) {
    console_print_counter(F("failsafe "), _board->failsafe() ? 1u : 0u);
    console_print_counter(F("control_steps "), _board->control_steps());
    console_print_counter(F("frames_ok "), _board->link().counters().ok);
    console_print_counter(F("frames_rejected "), _board->link().counters().rejected());
    console_print_counter(F("frames_lost "), _board->link().counters().lost);
  }
  console_print_counter(F("link_received "), _link.counters().frames_received);
  console_print_counter(F("link_receive_errors "), _link.counters().receive_errors);
  console_print_counter(F("status_published "), _link.counters().frames_sent);
  console_print_counter(F("status_dropped "), _link.counters().send_dropped);
  const TwiCounters t = twi_counters();
  console_print_counter(F("twi_slave_frames "), t.slave_frames);
  console_print_counter(F("twi_slave_reads "), t.slave_reads);
  console_print_counter(F("twi_slave_resets "), t.slave_resets);
  console_print_counter(F("twi_bus_errors "), t.bus_errors);
  const ShieldCommand& s = shield_state();
  console_print_counter(F("latch "), s.latch);
  for (uint8_t m = 0; m < kShieldMotors; ++m) {
    console_port.print(F(" pwm"));
    console_port.print(m + 1);
    console_port.print(' ');
    console_port.print(s.pwm[m]);
  }
  console_port.println();
}

}  // namespace hal
}  // namespace rover
