// SPDX-License-Identifier: MIT
#pragma once
// The TWI (I2C) state machine of the ATmega2560 (datasheet ch. 24, "2-wire Serial Interface"),
// without the registers: the TWI interrupt hands the status code (TWSR & 0xF8) and TWDR to
// TwiEngine::on_status(), which returns the TWDR byte to load and the TWCR value to write. Keeping
// it free of avr/io.h lets the host tests drive it through every status sequence (NACKs, bus
// errors, lost arbitration, overlong slave writes), and TwiWatch decides the timeouts that keep
// motor noise on the bus from hanging a board: the loop aborts a transfer that exceeds its time
// budget and resets a slave that stalls mid-transfer.
//
// Master side: a queue of TwiTransfer descriptors owned by the drivers; one is on the bus at a time
// and the next follows with STOP+START in the same TWCR write, so the queue drains without the
// loop. Slave side: writes from the master are delivered at STOP into a TwiSlaveMailbox; reads are
// answered from a published reply buffer (double-buffered by the caller, see slave_reply_busy()).
// Concurrency: on_status() runs in the ISR; every other method must be called with interrupts off.
#include <stddef.h>
#include <stdint.h>

namespace rover {
namespace hal {

/// TWCR bits (the engine returns register values).
constexpr uint8_t kTwcrTwint = 0x80;
constexpr uint8_t kTwcrTwea = 0x40;
constexpr uint8_t kTwcrTwsta = 0x20;
constexpr uint8_t kTwcrTwsto = 0x10;
constexpr uint8_t kTwcrTwen = 0x04;
constexpr uint8_t kTwcrTwie = 0x01;

/// TWSR status codes with the prescaler bits masked (datasheet tables 24-3 .. 24-7).
namespace twsr {
constexpr uint8_t kBusError = 0x00;
constexpr uint8_t kStart = 0x08;
constexpr uint8_t kRepeatedStart = 0x10;
constexpr uint8_t kMtSlaAck = 0x18;
constexpr uint8_t kMtSlaNack = 0x20;
constexpr uint8_t kMtDataAck = 0x28;
constexpr uint8_t kMtDataNack = 0x30;
constexpr uint8_t kArbitrationLost = 0x38;
constexpr uint8_t kMrSlaAck = 0x40;
constexpr uint8_t kMrSlaNack = 0x48;
constexpr uint8_t kMrDataAck = 0x50;
constexpr uint8_t kMrDataNack = 0x58;
constexpr uint8_t kSrSlaAck = 0x60;
constexpr uint8_t kSrArbLostSlaAck = 0x68;
constexpr uint8_t kSrGcallAck = 0x70;
constexpr uint8_t kSrArbLostGcallAck = 0x78;
constexpr uint8_t kSrDataAck = 0x80;
constexpr uint8_t kSrDataNack = 0x88;
constexpr uint8_t kSrGcallDataAck = 0x90;
constexpr uint8_t kSrGcallDataNack = 0x98;
constexpr uint8_t kSrStop = 0xA0;
constexpr uint8_t kStSlaAck = 0xA8;
constexpr uint8_t kStArbLostSlaAck = 0xB0;
constexpr uint8_t kStDataAck = 0xB8;
constexpr uint8_t kStDataNack = 0xC0;
constexpr uint8_t kStLastDataAck = 0xC8;
constexpr uint8_t kNoInfo = 0xF8;
}  // namespace twsr

/// Outcome of a master transfer.
enum class TwiResult : uint8_t {
  kIdle = 0,             ///< never submitted
  kPending = 1,          ///< queued or on the bus
  kOk = 2,               ///< every byte written and read
  kAddressNack = 3,      ///< no device answered the address
  kDataNack = 4,         ///< the device refused a written byte
  kArbitrationLost = 5,  ///< another master (or noise) took the bus
  kBusError = 6,         ///< illegal START/STOP seen (noise on SDA/SCL)
  kTimeout = 7,          ///< exceeded its time budget; the TWI was reset and the bus clocked free
};

/// Short lower-case name ("ok", "address_nack", ...).
const char* twi_result_name(TwiResult result);

/// One master transaction: write tx_len bytes, then (repeated START) read rx_len bytes. Either
/// length may be 0 (not both). The descriptor and its buffers belong to the driver and must stay
/// untouched while result == kPending.
struct TwiTransfer {
  /// 7-bit device address.
  uint8_t address{0};
  const uint8_t* tx{nullptr};
  uint8_t tx_len{0};
  uint8_t* rx{nullptr};
  uint8_t rx_len{0};
  /// Written by the engine; kPending from submit() until the transfer ends.
  volatile TwiResult result{TwiResult::kIdle};
  /// Bytes read so far.
  volatile uint8_t rx_count{0};

  /// Set up a register write (tx only) or a register read (tx then rx).
  void set(uint8_t addr, const uint8_t* tx_data, uint8_t tx_n, uint8_t* rx_data, uint8_t rx_n) {
    address = addr;
    tx = tx_data;
    tx_len = tx_n;
    rx = rx_data;
    rx_len = rx_n;
  }
  /// Current outcome, and bytes read (non-volatile copies).
  TwiResult status() const { return result; }
  uint8_t received() const { return rx_count; }
  /// Not queued and not on the bus.
  bool done() const { return result != TwiResult::kPending; }
  bool ok() const { return result == TwiResult::kOk; }
};

/// Largest slave write kept [bytes] (the Wire library's buffer, link::kWireBufferSize).
constexpr uint8_t kTwiFrameCapacity = 32;

/// One write received as a slave. size counts every byte the master sent (saturating at 255), so
/// an overlong transfer is visible as such; bytes holds the first kTwiFrameCapacity of them.
struct TwiFrame {
  uint8_t size{0};
  uint8_t bytes[kTwiFrameCapacity]{};
};

/// Frames received as a slave, in order, for the loop (filled in the ISR at STOP).
class TwiSlaveMailbox {
 public:
  /// A sensor frame and a GPS frame per control tick, the most a loop pass ever sees.
  static constexpr uint8_t kFrames = 2;
  /// Oldest frame, left in its slot until drop(); nullptr when empty. Caller: interrupts off for
  /// the call only: the interrupt fills free slots alone, so the frame may be read (in place,
  /// without a copy) with interrupts on until drop().
  const TwiFrame* front() const;
  /// Free the oldest frame's slot. Caller: interrupts off.
  void drop();
  uint8_t size() const { return _count; }
  /// Frames refused because the loop had not emptied the mailbox.
  uint16_t dropped() const { return _dropped; }

 private:
  friend class TwiEngine;
  TwiFrame* begin_write();  // slot for the next frame, or nullptr when full
  void commit();

  TwiFrame _frames[kFrames];
  uint8_t _head{0};
  uint8_t _count{0};
  uint16_t _dropped{0};
};

/// Register writes the interrupt must perform after a status code.
struct TwiStep {
  /// Value to write to TWCR (always with TWINT, which clears the interrupt flag).
  uint8_t twcr{0};
  /// Byte to load into TWDR first, when load is true.
  uint8_t data{0};
  bool load{false};
};

/// Counters since construction.
struct TwiCounters {
  uint16_t transfers_ok{0};
  uint16_t address_nacks{0};
  uint16_t data_nacks{0};
  uint16_t arbitration_lost{0};
  uint16_t bus_errors{0};
  uint16_t timeouts{0};
  uint16_t slave_frames{0};
  uint16_t slave_reads{0};
  uint16_t slave_resets{0};
};

/// The TWI protocol engine: master queue + slave receiver/transmitter.
class TwiEngine {
 public:
  /// The sensor board has at most six transfers outstanding: gyro, compass, LCD, two frame writes
  /// and the status read.
  static constexpr uint8_t kQueueSize = 6;

  /// Answer our own address (the address itself is in TWAR); frames go to *mailbox. nullptr: master only.
  void enable_slave(TwiSlaveMailbox* mailbox) { _mailbox = mailbox; }
  bool slave_enabled() const { return _mailbox != nullptr; }
  /// TWCR between transfers: enabled, interrupt on, acknowledging our address when a slave.
  uint8_t idle_twcr() const {
    return static_cast<uint8_t>(kTwcrTwen | kTwcrTwie | (_mailbox != nullptr ? kTwcrTwea : 0u));
  }

  /// Queue a transfer (result becomes kPending); false when the queue is full, the descriptor is
  /// already pending or empty (both lengths 0).
  bool submit(TwiTransfer* t);
  /// When no transfer is on the bus and one is queued, make it current and return the TWCR value
  /// that requests a START; 0 when there is nothing to start. The caller must not write it while
  /// a STOP is still being sent (TWCR.TWSTO set).
  uint8_t kick();
  /// Advance on one TWI interrupt: status = TWSR & 0xF8, data_in = TWDR.
  TwiStep on_status(uint8_t status, uint8_t data_in);
  /// End the transfer on the bus with `why` (the caller reset the hardware: timeout).
  void abort_current(TwiResult why);
  /// The slave was stuck mid-transfer and the caller reset the hardware: forget the partial transfer.
  void reset_slave();

  /// A master transfer is on the bus.
  bool master_active() const { return _cur != nullptr; }
  /// Queued transfers, not counting the one on the bus.
  uint8_t queued() const { return _count; }
  /// Changes whenever a new transfer goes on the bus (for TwiWatch).
  uint16_t master_serial() const { return _serial; }
  /// Bytes of the transfer on the bus (address bytes included), for its time budget.
  uint8_t master_bytes() const;
  /// Addressed as a slave, between our address and the end of the transfer.
  bool slave_active() const { return _slave_rx || _slave_tx; }
  /// Changes on every slave byte (for TwiWatch).
  uint16_t slave_progress() const { return _slave_progress; }

  /// Publish the reply to the next master read; the buffer must stay valid until another reply is
  /// published and slave_reply_busy() is false for it.
  void set_slave_reply(const uint8_t* data, uint8_t len) {
    _reply = data;
    _reply_len = len;
  }
  /// True while a master read is being answered from `data`.
  bool slave_reply_busy(const uint8_t* data) const { return _slave_tx && _tx_src == data; }

  const TwiCounters& counters() const { return _counters; }

 private:
  TwiStep finish(TwiResult result);
  TwiStep step(uint8_t twcr) const {
    TwiStep s;
    s.twcr = twcr;
    return s;
  }
  TwiStep load(uint8_t twcr, uint8_t data) const {
    TwiStep s;
    s.twcr = twcr;
    s.data = data;
    s.load = true;
    return s;
  }
  uint8_t base() const { return static_cast<uint8_t>(kTwcrTwint | idle_twcr()); }
  TwiStep on_slave(uint8_t status, uint8_t data_in);
  TwiStep slave_send_next();

  // Master.
  TwiTransfer* _queue[kQueueSize]{};
  uint8_t _head{0};
  uint8_t _count{0};
  TwiTransfer* _cur{nullptr};
  uint8_t _tx_i{0};
  uint8_t _rx_i{0};
  bool _reading{false};
  uint16_t _serial{0};

  // Slave.
  TwiSlaveMailbox* _mailbox{nullptr};
  TwiFrame* _rx_frame{nullptr};
  bool _slave_rx{false};
  bool _slave_tx{false};
  uint8_t _rx_size{0};
  const uint8_t* _reply{nullptr};
  uint8_t _reply_len{0};
  const uint8_t* _tx_src{nullptr};
  uint8_t _tx_src_len{0};
  uint8_t _tx_pos{0};
  uint16_t _slave_progress{0};

  TwiCounters _counters;
};

/// Time budgets of TwiWatch.
struct TwiWatchParams {
  /// Fixed part of a master transfer's budget: START, STOP, a slave's clock stretching [us].
  uint32_t master_base_us{2000};
  /// Per byte on the bus, 9 clocks at the bus clock, doubled for margin [us] (100 kHz: 2 x 90 us).
  uint16_t master_byte_us{180};
  /// A slave addressed with no byte for this long is reset (the master vanished mid-transfer) [us].
  uint32_t slave_stall_us{10000};
};

/// What TwiWatch::check() found.
enum class TwiWatchAction : uint8_t {
  kNone = 0,
  kAbortMaster = 1,  ///< reset the TWI, abort the transfer with kTimeout, recover the bus
  kResetSlave = 2,   ///< reset the TWI and forget the partial slave transfer
};

/// Timeout supervision from the loop (the interrupt has no clock): call check() every loop pass.
class TwiWatch {
 public:
  explicit TwiWatch(const TwiWatchParams& params = TwiWatchParams()) : _params(params) {}
  /// Budget of a master transfer of `bytes` bytes [us].
  uint32_t budget_us(uint8_t bytes) const {
    return _params.master_base_us + static_cast<uint32_t>(bytes) * _params.master_byte_us;
  }
  /// Look at the engine's progress markers at now_us [us]; call with interrupts off.
  TwiWatchAction check(uint32_t now_us, const TwiEngine& engine);
  /// Forget what was seen (after a reset).
  void restart() {
    _have_master = false;
    _have_slave = false;
  }
  void set_params(const TwiWatchParams& params) { _params = params; }

 private:
  TwiWatchParams _params;
  bool _have_master{false};
  uint16_t _master_serial{0};
  uint32_t _master_since_us{0};
  uint32_t _master_budget_us{0};
  bool _have_slave{false};
  uint16_t _slave_progress{0};
  uint32_t _slave_since_us{0};
};

}  // namespace hal
}  // namespace rover
