// SPDX-License-Identifier: MIT
#pragma once
// Three HC-SR04 sonars, fired one at a time when SensorBoard::tick() says so (fire_sonar,
// sonar_to_fire), so they never hear each other's pings. The echo is timed by the pin-change
// interrupt PCINT2 (A8..A10, one vector for the three; only the armed sonar's pin is unmasked) with
// EchoTimer; the loop never waits for an echo (no pulseIn).
#include <stdint.h>

#include "hal_avr/echo_timer.h"
#include "rover/app/sensor_board.h"
#include "rover/sensing/sonar.h"

namespace rover {
namespace hal {

/// Trigger pins low, echo pins inputs (pull-up: a disconnected sonar reads kNoEcho), PCINT2 on.
void sonars_begin(const EchoTimerParams& params = EchoTimerParams());
/// Send the 10 us trigger pulse of sonar `id` at now_us and arm its echo capture; a measurement of
/// another sonar still in progress is reported first by sonars_service().
void sonars_fire(sensing::SonarId id, uint32_t now_us);
/// Report a finished measurement into in->echo_us / echo_fresh.
void sonars_service(uint32_t now_us, app::SensorInputs* in);
/// Measurements reported, and of those without any echo pulse.
uint32_t sonars_measurements();
uint32_t sonars_no_pulse();

}  // namespace hal
}  // namespace rover
