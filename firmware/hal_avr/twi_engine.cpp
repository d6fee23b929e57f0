// SPDX-License-Identifier: MIT
#include "hal_avr/twi_engine.h"

namespace rover {
namespace hal {

const char* twi_result_name(TwiResult result) {
  switch (result) {
    case TwiResult::kIdle:
      return "idle";
    case TwiResult::kPending:
      return "pending";
    case TwiResult::kOk:
      return "ok";
    case TwiResult::kAddressNack:
      return "address_nack";
    case TwiResult::kDataNack:
      return "data_nack";
    case TwiResult::kArbitrationLost:
      return "arbitration_lost";
    case TwiResult::kBusError:
      return "bus_error";
    case TwiResult::kTimeout:
      return "timeout";
  }
  return "?";
}

// ---- slave mailbox -------------------------------------------------------------------------------

const TwiFrame* TwiSlaveMailbox::front() const { return _count == 0 ? nullptr : &_frames[_head]; }

void TwiSlaveMailbox::drop() {
  if (_count == 0) return;
  _head = static_cast<uint8_t>((_head + 1u) % kFrames);
  --_count;
}

TwiFrame* TwiSlaveMailbox::begin_write() {
  if (_count == kFrames) return nullptr;
  return &_frames[(_head + _count) % kFrames];
}

void TwiSlaveMailbox::commit() {
  if (_count < kFrames) ++_count;
}

// ---- master --------------------------------------------------------------------------------------

bool TwiEngine::submit(TwiTransfer* t) {
  if (t == nullptr || t->result == TwiResult::kPending || _count == kQueueSize) return false;
  if (t->tx_len == 0 && t->rx_len == 0) return false;
  t->result = TwiResult::kPending;
  t->rx_count = 0;
  _queue[(_head + _count) % kQueueSize] = t;
  ++_count;
  return true;
}

uint8_t TwiEngine::kick() {
  if (_cur != nullptr || _count == 0 || slave_active()) return 0;
  _cur = _queue[_head];
  _head = static_cast<uint8_t>((_head + 1u) % kQueueSize);
  --_count;
  _tx_i = 0;
  _rx_i = 0;
  _reading = _cur->tx_len == 0;
  ++_serial;
  return static_cast<uint8_t>(base() | kTwcrTwsta);
}

uint8_t TwiEngine::master_bytes() const {
  if (_cur == nullptr) return 0;
  const uint16_t n = static_cast<uint16_t>(_cur->tx_len + _cur->rx_len + 2u);
  return static_cast<uint8_t>(n < 255u ? n : 255u);
}

TwiStep TwiEngine::finish(TwiResult result) {
  switch (result) {
    case TwiResult::kOk:
      ++_counters.transfers_ok;
      break;
    case TwiResult::kAddressNack:
      ++_counters.address_nacks;
      break;
    case TwiResult::kDataNack:
      ++_counters.data_nacks;
      break;
    case TwiResult::kArbitrationLost:
      ++_counters.arbitration_lost;
      break;
    case TwiResult::kBusError:
      ++_counters.bus_errors;
      break;
    case TwiResult::kTimeout:
      ++_counters.timeouts;
      break;
    case TwiResult::kIdle:
    case TwiResult::kPending:
      break;
  }
  if (_cur != nullptr) {
    _cur->rx_count = _rx_i;
    _cur->result = result;
    _cur = nullptr;
  }
  // The next queued transfer follows at once: TWSTO|TWSTA sends STOP then START (datasheet
  // tables 24-3/24-4, valid in every master state that ends a transfer here).
  const uint8_t next = kick();
  return step(next != 0 ? static_cast<uint8_t>(next | kTwcrTwsto) : static_cast<uint8_t>(base() | kTwcrTwsto));
}

void TwiEngine::abort_current(TwiResult why) {
  if (_cur == nullptr) return;
  // Counted like a finished transfer, but the hardware was reset by the caller: no TWCR step.
  switch (why) {
    case TwiResult::kTimeout:
      ++_counters.timeouts;
      break;
    case TwiResult::kBusError:
      ++_counters.bus_errors;
      break;
    default:
      break;
  }
  _cur->rx_count = _rx_i;
  _cur->result = why;
  _cur = nullptr;
}

TwiStep TwiEngine::on_status(uint8_t status, uint8_t data_in) {
  switch (status) {
    case twsr::kStart:
    case twsr::kRepeatedStart:
      if (_cur == nullptr) return step(static_cast<uint8_t>(base() | kTwcrTwsto));  // nothing to send
      if (!_reading && _cur->tx_len > 0) return load(base(), static_cast<uint8_t>(_cur->address << 1));
      _reading = true;
      return load(base(), static_cast<uint8_t>((_cur->address << 1) | 1u));

    case twsr::kMtSlaAck:
    case twsr::kMtDataAck:
      if (_cur == nullptr) return step(static_cast<uint8_t>(base() | kTwcrTwsto));
      if (_tx_i < _cur->tx_len) return load(base(), _cur->tx[_tx_i++]);
      if (_cur->rx_len > 0) {
        _reading = true;
        return step(static_cast<uint8_t>(base() | kTwcrTwsta));  // repeated START, then SLA+R
      }
      return finish(TwiResult::kOk);

    case twsr::kMtSlaNack:
    case twsr::kMrSlaNack:
      return finish(TwiResult::kAddressNack);
    case twsr::kMtDataNack:
      return finish(TwiResult::kDataNack);

    case twsr::kArbitrationLost: {
      // Another master (or a glitch) won the bus: give it up without a STOP; the driver retries.
      TwiStep s = finish(TwiResult::kArbitrationLost);
      s.twcr = static_cast<uint8_t>(s.twcr & ~kTwcrTwsto);
      return s;
    }

    case twsr::kMrSlaAck:
      if (_cur == nullptr) return step(static_cast<uint8_t>(base() | kTwcrTwsto));
      // ACK every byte but the last, which is NACKed to end the read (TWEA selects the reply).
      return step(static_cast<uint8_t>(_cur->rx_len > 1 ? (base() | kTwcrTwea) : (base() & ~kTwcrTwea)));

    case twsr::kMrDataAck:
      if (_cur == nullptr) return step(static_cast<uint8_t>(base() | kTwcrTwsto));
      if (_rx_i < _cur->rx_len) _cur->rx[_rx_i++] = data_in;
      _cur->rx_count = _rx_i;
      return step(static_cast<uint8_t>(_rx_i + 1u < _cur->rx_len ? (base() | kTwcrTwea) : (base() & ~kTwcrTwea)));

    case twsr::kMrDataNack:
      if (_cur != nullptr && _rx_i < _cur->rx_len) _cur->rx[_rx_i++] = data_in;
      return finish(TwiResult::kOk);

    case twsr::kBusError: {
      // TWSTO|TWINT releases the lines without sending a STOP (datasheet 24.7.5).
      ++_counters.bus_errors;
      if (_cur != nullptr) {
        _cur->rx_count = _rx_i;
        _cur->result = TwiResult::kBusError;
        _cur = nullptr;
      }
      _slave_rx = false;
      _slave_tx = false;
      return step(static_cast<uint8_t>(base() | kTwcrTwsto));
    }

    case twsr::kNoInfo:
      return step(base());

    default:
      return on_slave(status, data_in);
  }
}

// ---- slave ---------------------------------------------------------------------------------------

void TwiEngine::reset_slave() {
  _slave_rx = false;
  _slave_tx = false;
  _rx_frame = nullptr;
  _tx_src = nullptr;
  ++_counters.slave_resets;
}

TwiStep TwiEngine::on_slave(uint8_t status, uint8_t data_in) {
  ++_slave_progress;
  switch (status) {
    case twsr::kSrSlaAck:
    case twsr::kSrArbLostSlaAck:
    case twsr::kSrGcallAck:
    case twsr::kSrArbLostGcallAck:
      if (status == twsr::kSrArbLostSlaAck || status == twsr::kSrArbLostGcallAck) {
        // We lost arbitration as a master and are now addressed: the master transfer is retried.
        if (_cur != nullptr) {
          _cur->rx_count = 0;
          _cur->result = TwiResult::kArbitrationLost;
          _cur = nullptr;
          ++_counters.arbitration_lost;
        }
      }
      _slave_rx = true;
      _slave_tx = false;
      _rx_size = 0;
      _rx_frame = _mailbox != nullptr ? _mailbox->begin_write() : nullptr;
      return step(base());  // TWEA stays set: ACK the data that follows

    case twsr::kSrDataAck:
    case twsr::kSrGcallDataAck:
    case twsr::kSrDataNack:
    case twsr::kSrGcallDataNack:
      if (_slave_rx) {
        if (_rx_frame != nullptr && _rx_size < kTwiFrameCapacity) _rx_frame->bytes[_rx_size] = data_in;
        if (_rx_size < 255u) ++_rx_size;
      }
      // Keep ACKing past the buffer: the master learns nothing from a NACK, and the receiver sees
      // the full length and rejects the frame as too long (link::DecodeStatus::kBadLength).
      return step(base());

    case twsr::kSrStop:
      if (_slave_rx) {
        if (_rx_frame != nullptr) {
          _rx_frame->size = _rx_size;
          _mailbox->commit();
          ++_counters.slave_frames;
        } else if (_mailbox != nullptr) {
          ++_mailbox->_dropped;
        }
      }
      _slave_rx = false;
      _rx_frame = nullptr;
      return step(base());

    case twsr::kStSlaAck:
    case twsr::kStArbLostSlaAck:
      if (status == twsr::kStArbLostSlaAck && _cur != nullptr) {
        _cur->rx_count = 0;
        _cur->result = TwiResult::kArbitrationLost;
        _cur = nullptr;
        ++_counters.arbitration_lost;
      }
      _slave_rx = false;
      _slave_tx = true;
      _tx_src = _reply;
      _tx_src_len = _reply != nullptr ? _reply_len : 0;
      _tx_pos = 0;
      ++_counters.slave_reads;
      return slave_send_next();

    case twsr::kStDataAck:
      return slave_send_next();

    case twsr::kStDataNack:
    case twsr::kStLastDataAck:
      _slave_tx = false;
      _tx_src = nullptr;
      return step(base());

    default:
      // A code this engine does not handle: do not leave the interrupt flag set.
      return step(base());
  }
}

TwiStep TwiEngine::slave_send_next() {
  // Past the reply (or with none) the bus reads 0xFF, which fails the frame CRC at the master.
  const uint8_t b = _tx_pos < _tx_src_len ? _tx_src[_tx_pos] : 0xFFu;
  if (_tx_pos < 255u) ++_tx_pos;
  const bool more = _tx_pos < _tx_src_len;
  // TWEA = 0 with the last byte: the TWI expects the master's NACK and then leaves the transfer.
  return load(static_cast<uint8_t>(more ? base() : (base() & ~kTwcrTwea)), b);
}

// ---- watch ---------------------------------------------------------------------------------------

TwiWatchAction TwiWatch::check(uint32_t now_us, const TwiEngine& engine) {
  if (engine.master_active()) {
    if (!_have_master || engine.master_serial() != _master_serial) {
      _have_master = true;
      _master_serial = engine.master_serial();
      _master_since_us = now_us;
      _master_budget_us = budget_us(engine.master_bytes());
    } else if (now_us - _master_since_us > _master_budget_us) {
      _have_master = false;
      return TwiWatchAction::kAbortMaster;
    }
  } else {
    _have_master = false;
  }
  if (engine.slave_active()) {
    if (!_have_slave || engine.slave_progress() != _slave_progress) {
      _have_slave = true;
      _slave_progress = engine.slave_progress();
      _slave_since_us = now_us;
    } else if (now_us - _slave_since_us > _params.slave_stall_us) {
      _have_slave = false;
      return TwiWatchAction::kResetSlave;
    }
  } else {
    _have_slave = false;
  }
  return TwiWatchAction::kNone;
}

}  // namespace hal
}  // namespace rover
