// SPDX-License-Identifier: MIT
#pragma once
// Host stand-in for the board's TWI bus (hal_avr/twi.h): the portable chip drivers queue their
// TwiTransfer descriptors here and simulated I2C devices answer them. A transfer completes at
// once (its result is there on the driver's next service()), unless the test holds it pending.
#include <stdint.h>

#include <map>
#include <vector>

#include "hal_avr/twi.h"

namespace fake {

/// An I2C device: a master write delivers the bytes, a master read asks for n bytes.
/// Returning false NACKs the transfer (address NACK when it is the first thing refused).
struct Device {
  virtual ~Device() = default;
  virtual bool write(const uint8_t* data, size_t n) = 0;
  virtual bool read(uint8_t* data, size_t n) = 0;
};

/// A register device (MPU6050, HMC5883L, QMC5883L): the first written byte sets the register
/// pointer, further bytes write registers, reads return registers, the pointer auto-increments.
struct RegisterDevice : Device {
  uint8_t regs[256]{};
  uint8_t pointer{0};
  bool nack{false};
  /// (register, value) of every register write, in order.
  std::vector<std::pair<uint8_t, uint8_t>> writes;
  bool write(const uint8_t* data, size_t n) override;
  bool read(uint8_t* data, size_t n) override;
  /// Called before a read of register r (to refresh data registers); default nothing.
  virtual void on_read(uint8_t r) { (void)r; }
};

/// One transfer as the bus saw it.
struct Record {
  uint8_t address;
  std::vector<uint8_t> tx;
  uint8_t rx_len;
  rover::hal::TwiResult result;
};

class Bus {
 public:
  static Bus& get();
  void reset();
  void attach(uint8_t address, Device* device) { _devices[address] = device; }
  void detach(uint8_t address) { _devices.erase(address); }

  /// twi_submit() refuses everything (a full queue).
  bool refuse{false};
  /// Transfers stay kPending until complete_all().
  bool hold{false};
  /// Every address gets no answer and every transfer ends with this result instead (kTimeout:
  /// a bus locked low; kIdle = off).
  rover::hal::TwiResult force{rover::hal::TwiResult::kIdle};
  int recoveries{0};
  std::vector<Record> log;

  bool submit(rover::hal::TwiTransfer* t);
  void complete_all();

 private:
  void run(rover::hal::TwiTransfer* t);
  std::map<uint8_t, Device*> _devices;
  std::vector<rover::hal::TwiTransfer*> _held;
};

}  // namespace fake
