// SPDX-License-Identifier: MIT
#pragma once
// Wheel encoders (FC-02 slotted discs) on INT4 (D2, left) and INT5 (D3, right), interrupting on
// both edges: each ISR only pushes micros() into its wheel's rover::sensing::EncoderEdgeQueue.
// Debounce and speed are core work (sensing::EncoderSpeed), on the timestamps.
#include <stdint.h>

#include "rover/app/sensor_board.h"

namespace rover {
namespace hal {

/// Configure the pins (input, pull-up) and enable both interrupts on any edge.
void encoders_begin();
/// Move the edges queued up to now_us into the tick's inputs, oldest first, at most
/// SensorInputs::kMaxEdges per wheel. Edges stamped after now_us (the interrupt ran after the loop
/// read the clock) and any beyond kMaxEdges stay queued for the next tick, so the board never sees
/// an edge from its future.
void encoders_drain(uint32_t now_us, app::SensorInputs* in);
/// Edges lost because a queue was full (since boot), left and right.
uint16_t encoder_dropped_left();
uint16_t encoder_dropped_right();

}  // namespace hal
}  // namespace rover
