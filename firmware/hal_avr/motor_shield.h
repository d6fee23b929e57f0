// SPDX-License-Identifier: MIT
#pragma once
// The L293D/74HC595 motor shield on the motor board: shift the direction byte into the 74HC595
// (latch D12, clock D4, data D8, output enable D7) and set the four enable PWMs (D11, D3, D6, D5 on
// the timers the Arduino core runs at ~490 Hz; the registers analogWrite() would set, written
// directly). Two motors per side (shield_bits.h ShieldLayout).
#include <stdint.h>

#include "hal_avr/shield_bits.h"
#include "rover/app/motor_board.h"

namespace rover {
namespace hal {

/// Safe state first: enables low (motors coast), latch cleared, then the 74HC595 outputs enabled.
void shield_begin(const ShieldLayout& layout = ShieldLayout());
/// Apply a left/right command (only what changed is rewritten; an unchanged command costs a compare).
void shield_write(const app::MotorSide& left, const app::MotorSide& right);
/// Everything off (motors coast).
void shield_release();
/// Last latch byte and PWMs written.
const ShieldCommand& shield_state();

}  // namespace hal
}  // namespace rover
