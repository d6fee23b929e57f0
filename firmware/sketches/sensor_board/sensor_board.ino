// SPDX-License-Identifier: MIT
// megarover sensor board (Arduino Mega 2560): read the HAL, tick rover::app::SensorBoard, write the
// HAL. The logic is firmware/core, the drivers firmware/hal_avr (SensorHal builds the board once
// the configuration and the compass chip are known); the pin map is docs/wiring.md.
// Build and flash: make firmware; make upload BOARD=sensor PORT=/dev/ttyACM0.
#include <Arduino.h>

#include "hal_avr/sensor_hal.h"
#include "hal_avr/system.h"
#include "rover/app/sensor_board.h"

namespace {
rover::hal::SensorHal g_hal;
rover::app::SensorInputs g_inputs;
rover::app::SensorBoard* g_board = nullptr;
}  // namespace

void setup() { g_board = g_hal.begin(); }

void loop() {
  ROVER_MARK_LOOP_BEGIN();
  const uint32_t now_us = micros();
  g_hal.read(now_us, &g_inputs);
  ROVER_MARK_STEP_BEGIN();
  const rover::app::SensorOutputs& out = g_board->tick(now_us, g_inputs);
  ROVER_MARK_STEP_END();
  g_inputs.clear();
  g_hal.write(now_us, out);
  ROVER_MARK_LOOP_END();
}
