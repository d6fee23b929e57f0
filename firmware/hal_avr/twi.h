// SPDX-License-Identifier: MIT
#pragma once
// The board's TWI (I2C) bus: an interrupt-driven driver around TwiEngine (no Wire library, which
// blocks the loop for the whole transfer). Drivers queue TwiTransfer descriptors with twi_submit()
// and look at transfer.result in a later loop pass; twi_poll() (every loop pass) enforces the time
// budgets: a transfer that overruns is aborted with kTimeout, the TWI is reset and the bus is
// clocked free (bus_recovery.h), so a bus locked by motor noise costs a few milliseconds instead of
// hanging the board (the seed had to patch the TWI library for this fault).
// twi_submit() and twi_request_recovery() are the only calls the chip drivers make, so the drivers
// are portable: the host tests link a fake bus with simulated devices instead of twi.cpp.
#include <stdint.h>

#include "hal_avr/bus_recovery.h"
#include "hal_avr/twi_engine.h"

namespace rover {
namespace hal {

/// Queue a transfer; false when refused (queue full, descriptor already pending, nothing to do).
bool twi_submit(TwiTransfer* t);
/// Ask for a bus recovery (9 clocks + STOP, TWI reset) at the next twi_poll(), when the bus is idle.
void twi_request_recovery();

// ---- the AVR implementation (twi.cpp) -----------------------------------------------------------

/// Start the TWI at clock_hz [Hz] (SDA D20, SCL D21, internal pull-ups on; fit 4.7 kOhm external
/// ones on the bus). slave_address != 0 also answers that 7-bit address, writes going to *mailbox.
void twi_begin(uint32_t clock_hz, uint8_t slave_address = 0, TwiSlaveMailbox* mailbox = nullptr);
/// Timeouts, recovery, and starting queued transfers: call every loop pass with micros() [us].
void twi_poll(uint32_t now_us);
/// Oldest frame written to us as a slave, read in place until twi_drop_slave_frame(); nullptr
/// when none (TwiSlaveMailbox::front()).
const TwiFrame* twi_slave_frame();
void twi_drop_slave_frame();
/// Publish the reply to the master's next read (see TwiEngine::set_slave_reply).
void twi_set_slave_reply(const uint8_t* data, uint8_t len);
/// True while the master is reading `data` (it must not be overwritten then).
bool twi_slave_reply_busy(const uint8_t* data);
/// Counters of the engine.
TwiCounters twi_counters();
/// Bus recoveries performed, and the outcome of the last one.
uint16_t twi_recoveries();
BusRecovery twi_last_recovery();
/// Frames the slave mailbox refused (the loop was too slow).
uint16_t twi_slave_dropped();

}  // namespace hal
}  // namespace rover
