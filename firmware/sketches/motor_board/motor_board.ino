// SPDX-License-Identifier: MIT
// megarover motor board (Arduino Mega 2560 + L293D/74HC595 motor shield): read the HAL, tick
// rover::app::MotorBoard, write the HAL. MotorHal releases the motors before anything else at
// boot, and the board brakes until valid sensor frames arrive (MotorBoard failsafe).
// Pin map: docs/wiring.md. Build and flash: make firmware; make upload BOARD=motor PORT=/dev/ttyACM0.
#include <Arduino.h>

#include "hal_avr/motor_hal.h"
#include "hal_avr/system.h"
#include "rover/app/motor_board.h"

namespace {
rover::hal::MotorHal g_hal;
rover::app::MotorInputs g_inputs;
rover::app::MotorBoard* g_board = nullptr;
}  // namespace

void setup() { g_board = g_hal.begin(); }

void loop() {
  ROVER_MARK_LOOP_BEGIN();
  const uint32_t now_us = micros();
  g_hal.read(now_us, &g_inputs);
  ROVER_MARK_STEP_BEGIN();
  const rover::app::MotorOutputs& out = g_board->tick(now_us, g_inputs);
  ROVER_MARK_STEP_END();
  g_inputs.clear();
  g_hal.write(now_us, out);
  ROVER_MARK_LOOP_END();
}
