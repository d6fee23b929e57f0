// SPDX-License-Identifier: MIT
#include "hal_avr/board_link.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <string.h>

#include <new>

#include "hal_avr/rover_config.h"
#include "hal_avr/twi.h"
#include "hal_avr/uart.h"
#include "rover/link/frames.h"

namespace rover {
namespace hal {

namespace {
// Bytes taken from the UART per loop pass at most (115200 baud brings ~12 per ms; the ring holds 63).
constexpr uint8_t kUartBurst = 32;

bool uart_send(const uint8_t* frame, uint8_t len) {
  uint8_t packet[link::kUartMaxEncodedSize];
  const size_t n = link::uart_encode_frame(frame, len, packet, sizeof packet);
  return n > 0 && link_uart_write(packet, static_cast<uint8_t>(n));
}

// Feed what the UART received to the deframer; calls on_packet for each complete packet.
template <class F>
void uart_receive(link::UartDeframer* deframer, F on_packet) {
  uint8_t buf[kUartBurst];
  const uint8_t n = link_uart_read(buf, sizeof buf);
  for (uint8_t i = 0; i < n; ++i) {
    if (deframer->push(buf[i])) on_packet(deframer->packet(), deframer->packet_size());
  }
}
}  // namespace

// ---- sensor board --------------------------------------------------------------------------------

void SensorLink::begin(LinkTransport transport) {
  if (_started) return;
  _started = true;
  _transport = transport;
  if (_transport == LinkTransport::kUart) {
    new (&_p.uart) link::UartDeframer();
    link_uart_begin(config::kLinkUartBaud);
  } else {
    new (&_p.i2c) I2c();
  }
}

void SensorLink::collect_writes() {
  I2c& p = _p.i2c;
  for (uint8_t i = 0; i < 2; ++i) {
    if (p.write_counted[i] || !p.write[i].done()) continue;
    p.write_counted[i] = true;
    if (p.write[i].ok()) {
      ++_counters.frames_sent;
    } else {
      ++_counters.send_errors;
    }
  }
}

void SensorLink::send(const uint8_t* frame, uint8_t len) {
  if (!_started) return;
  if (len > link::kMaxFrameSize) len = link::kMaxFrameSize;
  if (_transport == LinkTransport::kUart) {
    if (uart_send(frame, len)) {
      ++_counters.frames_sent;
    } else {
      ++_counters.send_dropped;
    }
    return;
  }
  collect_writes();
  I2c& p = _p.i2c;
  for (uint8_t i = 0; i < 2; ++i) {
    if (!p.write[i].done()) continue;
    memcpy(p.write_buf[i], frame, len);
    p.write[i].set(link::kI2cAddress, p.write_buf[i], len, nullptr, 0);
    if (twi_submit(&p.write[i])) {
      p.write_counted[i] = false;
      return;
    }
    break;  // queue full
  }
  ++_counters.send_dropped;
}

void SensorLink::request_status() {
  if (!_started || _transport != LinkTransport::kI2c || _p.i2c.read_waiting) return;
  I2c& p = _p.i2c;
  p.read.set(link::kI2cAddress, nullptr, 0, p.read_buf, link::kStatusFrameSize);
  p.read_waiting = twi_submit(&p.read);
}

void SensorLink::service(uint32_t now_us, app::SensorInputs* in) {
  (void)now_us;
  _status_size = 0;
  if (!_started) return;
  if (_transport == LinkTransport::kI2c) {
    collect_writes();
    I2c& p = _p.i2c;
    if (p.read_waiting && p.read.done()) {
      p.read_waiting = false;
      if (p.read.ok()) {
        // A short read is passed as it is: the codec rejects it as kBadLength.
        _status_size = p.read.rx_count;
        memcpy(_status, p.read_buf, _status_size);
        ++_counters.frames_received;
      } else {
        ++_counters.receive_errors;
      }
    }
  } else {
    // Keep the newest packet; an older one of the same pass is superseded anyway.
    uart_receive(&_p.uart, [this](const uint8_t* packet, size_t size) {
      _status_size = static_cast<uint8_t>(size);
      memcpy(_status, packet, size);
      ++_counters.frames_received;
    });
  }
  if (_status_size > 0) {
    in->status_bytes = _status;
    in->status_size = _status_size;
  }
}

// ---- motor board ---------------------------------------------------------------------------------

void MotorLink::begin(LinkTransport transport) {
  if (_started) return;
  _started = true;
  _transport = transport;
  if (_transport == LinkTransport::kI2c) {
    new (&_p.i2c) I2c();
    twi_begin(config::kI2cClockHz, link::kI2cAddress, &_p.i2c.mailbox);
  } else {
    new (&_p.uart) link::UartDeframer();
    link_uart_begin(config::kLinkUartBaud);
  }
}

void MotorLink::service(uint32_t now_us, app::MotorInputs* in) {
  (void)now_us;
  if (!_started) return;
  if (_transport == LinkTransport::kI2c) {
    if (_p.i2c.pending != nullptr) try_publish();
    // Copied once, from the mailbox slot into *in: this runs on every loop pass.
    const TwiFrame* f;
    while (in->frame_count < app::MotorInputs::kMaxFrames && (f = twi_slave_frame()) != nullptr) {
      in->add_frame(f->bytes, f->size);  // size may exceed the bytes kept: rejected as kBadLength
      twi_drop_slave_frame();
      ++_counters.frames_received;
    }
    _counters.receive_errors = twi_slave_dropped();
    return;
  }
  uart_receive(&_p.uart, [this, in](const uint8_t* packet, size_t size) {
    if (in->add_frame(packet, size)) {
      ++_counters.frames_received;
    } else {
      ++_counters.receive_errors;
    }
  });
}

void MotorLink::publish_status(const uint8_t* frame, uint8_t len) {
  if (!_started) return;
  if (len > link::kStatusFrameSize) len = link::kStatusFrameSize;
  if (_transport == LinkTransport::kUart) {
    if (uart_send(frame, len)) {
      ++_counters.frames_sent;
    } else {
      ++_counters.send_dropped;
    }
    return;
  }
  if (_p.i2c.pending != nullptr) ++_counters.send_dropped;  // the previous one was never served
  _p.i2c.pending = frame;
  _p.i2c.pending_len = len;
  try_publish();
}

void MotorLink::try_publish() {
  // One reply buffer: it is rewritten only while no master read is using it, with interrupts off
  // so that no read can start halfway (29 bytes: ~20 us; the master's clock is stretched meanwhile).
  // A read in progress defers the copy to a later loop pass (the caller's frame stays valid).
  I2c& p = _p.i2c;
  const uint8_t sreg = SREG;
  cli();
  const bool busy = twi_slave_reply_busy(p.reply);
  if (!busy) {
    memcpy(p.reply, p.pending, p.pending_len);
    twi_set_slave_reply(p.reply, p.pending_len);
  }
  SREG = sreg;
  if (busy) return;  // retried by service() on the next loop pass
  p.pending = nullptr;
  ++_counters.frames_sent;
}

}  // namespace hal
}  // namespace rover
