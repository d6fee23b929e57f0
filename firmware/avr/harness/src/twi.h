// SPDX-License-Identifier: MIT
#pragma once
// I2C in simavr 1.6 is message level (avr_twi.h): START/ADDR/WRITE/READ/ACK/STOP messages on
// TWI_IRQ_OUTPUT (from the AVR) and TWI_IRQ_INPUT (to the AVR).
//  - AVR as master (sensor board -> MPU6050, compass, motor board; any board -> LCD): works.
//    TwiBus answers as the slave devices attached to it.
//  - AVR as slave (motor board at 0x08): simavr's slave state machine is broken in 1.6 (no
//    slave-transmitter data states, back-to-back messages overwrite each other). TwiSlaveDriver
//    therefore plays the bus master by doing what the TWI hardware does: it writes TWSR/TWDR,
//    raises the TWI vector and waits for the firmware to write TWCR with TWINT set (the clock
//    stretch ends), one byte time (9 bit clocks at bus_hz) per byte. The firmware's real slave
//    ISR runs. The TWCR write is seen through simavr's IO-memory IRQ of that register, because
//    1.6's TWINT bit itself is not reliable (its vector clears it on entry, writes may not).
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "avr_sim.h"

extern "C" {
#include <simavr/avr_twi.h>
}

namespace harness {

/// A device on the bus, seen from the AVR master.
class I2cDevice {
 public:
  virtual ~I2cDevice() = default;
  /// 7-bit address the device answers.
  virtual bool answers(uint8_t addr7) const = 0;
  /// START (or repeated START) addressed to this device; read = master reads.
  virtual void start(uint8_t addr7, bool read) { (void)addr7; (void)read; }
  /// A byte written by the master; return false to NACK it.
  virtual bool write(uint8_t b) { (void)b; return true; }
  /// Next byte the master reads.
  virtual uint8_t read() { return 0xFF; }
  /// STOP (or the START of another transfer).
  virtual void stop() {}
  virtual std::string name() const = 0;
};

/// Counts of what the AVR master did on the bus.
struct TwiBusStats {
  uint64_t starts{0};
  uint64_t nacked_addresses{0};
  uint64_t bytes_written{0};
  uint64_t bytes_read{0};
  uint64_t stops{0};
};

/// The harness side of simavr's TWI master path.
class TwiBus {
 public:
  explicit TwiBus(Avr& avr);
  void attach(I2cDevice* dev) { _devices.push_back(dev); }
  const TwiBusStats& stats() const { return _stats; }
  /// True between the AVR master's START and STOP.
  bool master_busy() const { return _current != nullptr || _in_transfer; }
  /// Per 7-bit address: transfers started.
  const uint64_t* starts_by_address() const { return _starts_by_addr; }

 private:
  void on_output(uint32_t value);
  void reply(uint8_t msg, uint8_t addr, uint8_t data);

  Avr& _avr;
  avr_irq_t* _in{nullptr};
  std::vector<I2cDevice*> _devices;
  I2cDevice* _current{nullptr};
  bool _in_transfer{false};
  TwiBusStats _stats;
  uint64_t _starts_by_addr[128]{};
};

/// One transfer the harness (as master) performs on the AVR slave.
struct SlaveTransfer {
  bool read{false};
  std::vector<uint8_t> bytes;  ///< write: bytes to send; read: filled with what was read
  size_t read_len{0};
  std::function<void(const SlaveTransfer&, bool ok)> done;
  /// Not a transfer: called in queue order (TwiSlaveDriver::submit_marker).
  std::function<void()> marker;
};

struct TwiSlaveStats {
  uint64_t writes_ok{0};
  uint64_t reads_ok{0};
  uint64_t nacks{0};      ///< address or data not acknowledged
  uint64_t timeouts{0};   ///< firmware did not service TWINT within the timeout
  uint64_t deferred{0};   ///< transfer postponed because the AVR was mastering the bus
};

/// Harness as I2C master of the AVR's TWI slave (see the header comment).
class TwiSlaveDriver {
 public:
  TwiSlaveDriver(Avr& avr, TwiBus* bus, uint32_t bus_hz);
  /// Queue a transfer; it starts when the previous one finished.
  void submit(SlaveTransfer t);
  /// Queue a call that runs when every transfer queued before it has finished.
  void submit_marker(std::function<void()> fn);
  bool idle() const { return _queue.empty() && !_active; }
  const TwiSlaveStats& stats() const { return _stats; }
  /// Address the firmware's TWAR holds (7-bit), 0 when it is no slave.
  uint8_t own_address() const;

 private:
  void begin();
  void set_state(uint8_t twsr);
  void wait_serviced(std::function<void()> next);
  void on_twcr_write(uint8_t v);
  void step_write(size_t i);
  void step_read(size_t i);
  void finish(bool ok);
  bool twea() const { return (_last_twcr & 0x40) != 0; }

  Avr& _avr;
  TwiBus* _bus;
  avr_twi_t* _twi{nullptr};
  double _byte_us;
  std::deque<SlaveTransfer> _queue;
  bool _active{false};
  SlaveTransfer _cur;
  uint64_t _wait_start{0};
  bool _waiting{false};
  uint32_t _wait_gen{0};
  std::function<void()> _next;
  uint8_t _last_twcr{0};
  TwiSlaveStats _stats;
};

}  // namespace harness
