// SPDX-License-Identifier: MIT
#pragma once
// I2C bus recovery (NXP UM10204 section 3.1.16 "Bus clear"): a slave that lost clocks mid-byte (a
// reset master, a noise spike on SCL) holds SDA low forever, and no START can be sent. Clocking SCL
// until the slave has shifted out its byte (at most 9 pulses) and ending with a STOP puts every
// slave back to idle. The pins are open drain: "low" drives 0, "release" lets the pull-up raise it.
// Portable over the pin access so that the host tests can run it against a simulated stuck slave.
#include <stdint.h>

namespace rover {
namespace hal {

/// Outcome of recover_i2c_bus().
enum class BusRecovery : uint8_t {
  kBusFree = 0,    ///< SDA and SCL were high: only a STOP was sent
  kRecovered = 1,  ///< SDA was held low and was released by clocking
  kSdaStuck = 2,   ///< SDA still low after 9 clocks (short to ground, dead device)
  kSclStuck = 3,   ///< SCL held low (a slave stretching the clock forever, or a short)
};

/// Short lower-case name ("bus_free", ...).
inline const char* bus_recovery_name(BusRecovery r) {
  switch (r) {
    case BusRecovery::kBusFree:
      return "bus_free";
    case BusRecovery::kRecovered:
      return "recovered";
    case BusRecovery::kSdaStuck:
      return "sda_stuck";
    case BusRecovery::kSclStuck:
      return "scl_stuck";
  }
  return "?";
}

/// Pins must provide: void scl_low(), scl_release(), sda_low(), sda_release(); bool scl_high(),
/// sda_high(); void wait() (half a clock period, 5 us for 100 kHz).
template <class Pins>
BusRecovery recover_i2c_bus(Pins& pins) {
  pins.sda_release();
  pins.scl_release();
  pins.wait();
  // A slave may stretch the clock for a while; give it 20 half periods (100 us at 100 kHz).
  for (uint8_t i = 0; i < 20 && !pins.scl_high(); ++i) pins.wait();
  if (!pins.scl_high()) return BusRecovery::kSclStuck;
  const bool was_held = !pins.sda_high();
  for (uint8_t i = 0; i < 9 && !pins.sda_high(); ++i) {
    pins.scl_low();
    pins.wait();
    pins.scl_release();
    pins.wait();
  }
  if (!pins.sda_high()) return BusRecovery::kSdaStuck;
  // STOP: SDA rises while SCL is high.
  pins.scl_low();
  pins.wait();
  pins.sda_low();
  pins.wait();
  pins.scl_release();
  pins.wait();
  pins.sda_release();
  pins.wait();
  return was_held ? BusRecovery::kRecovered : BusRecovery::kBusFree;
}

}  // namespace hal
}  // namespace rover
