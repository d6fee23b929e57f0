// SPDX-License-Identifier: MIT
#include "twi.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

extern "C" {
#include <simavr/sim_interrupts.h>
#include <simavr/sim_io.h>
#include <simavr/sim_regbit.h>
}

namespace harness {
namespace {

avr_twi_t* find_twi(avr_t* avr) {
  for (avr_io_t* io = avr->io_port; io; io = io->next) {
    if (io->kind && strcmp(io->kind, "twi") == 0) return reinterpret_cast<avr_twi_t*>(io);
  }
  return nullptr;
}

}  // namespace

// ---- AVR as master ---------------------------------------------------------------------------------

TwiBus::TwiBus(Avr& avr) : _avr(avr) {
  avr_t* a = avr.raw();
  _in = avr_io_getirq(a, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT);
  avr_irq_t* out = avr_io_getirq(a, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT);
  avr_irq_register_notify(
      out, [](avr_irq_t*, uint32_t value, void* param) { static_cast<TwiBus*>(param)->on_output(value); },
      this);
}

void TwiBus::reply(uint8_t msg, uint8_t addr, uint8_t data) {
  avr_raise_irq(_in, avr_twi_irq_msg(msg, addr, data));
}

void TwiBus::on_output(uint32_t value) {
  avr_twi_msg_irq_t m;
  m.u.v = value;
  const uint8_t msg = m.u.twi.msg;
  // Messages of simavr's slave path (the AVR addressed as a slave) carry COND_ADDR or come while
  // its state has COND_SLAVE; they are TwiSlaveDriver's business, not a master transfer.
  avr_twi_t* twi = find_twi(_avr.raw());
  if ((msg & TWI_COND_ADDR) || (twi && (twi->state & TWI_COND_SLAVE))) return;

  if (getenv("HARNESS_TWI_TRACE"))
    fprintf(stderr, "twi t=%.3f msg=%02x addr=%02x data=%02x\n", _avr.now_us() / 1000.0, msg, m.u.twi.addr, m.u.twi.data);
  if (msg & TWI_COND_STOP) {
    if (_current) _current->stop();
    _current = nullptr;
    _in_transfer = false;
    ++_stats.stops;
  }
  if (msg & TWI_COND_START) {
    if (_current) _current->stop();  // repeated START
    _current = nullptr;
    _in_transfer = true;
    const uint8_t addr8 = m.u.twi.addr;
    const uint8_t a7 = static_cast<uint8_t>(addr8 >> 1);
    ++_stats.starts;
    ++_starts_by_addr[a7 & 0x7F];
    for (I2cDevice* d : _devices) {
      if (d->answers(a7)) {
        _current = d;
        break;
      }
    }
    if (_current) {
      _current->start(a7, (addr8 & 1) != 0);
      reply(TWI_COND_ACK, addr8, 1);
    } else {
      ++_stats.nacked_addresses;  // no reply = NACK
    }
    return;
  }
  if (!_current) return;
  if (msg & TWI_COND_WRITE) {
    ++_stats.bytes_written;
    if (_current->write(m.u.twi.data)) reply(TWI_COND_ACK, m.u.twi.addr, 1);
  } else if (msg & TWI_COND_READ) {
    ++_stats.bytes_read;
    reply(TWI_COND_READ, m.u.twi.addr, _current->read());
  }
}

// ---- AVR as slave ----------------------------------------------------------------------------------

// TWSR status codes of the slave receiver / transmitter (ATmega2560 datasheet, tables 24-4/24-5).
constexpr uint8_t kSrAddrAck = 0x60;
constexpr uint8_t kSrDataAck = 0x80;
constexpr uint8_t kSrDataNack = 0x88;
constexpr uint8_t kSrStop = 0xA0;
constexpr uint8_t kStAddrAck = 0xA8;
constexpr uint8_t kStDataAck = 0xB8;
constexpr uint8_t kStDataNack = 0xC0;
constexpr uint8_t kStLastDataAck = 0xC8;
// Firmware has this long to service TWINT before the harness gives the transfer up [us]
// (Wire's own setWireTimeout default is 25 ms).
constexpr double kServiceTimeoutUs = 25000.0;

TwiSlaveDriver::TwiSlaveDriver(Avr& avr, TwiBus* bus, uint32_t bus_hz)
    : _avr(avr), _bus(bus), _twi(find_twi(avr.raw())), _byte_us(9.0 * 1e6 / bus_hz) {
  if (!_twi) return;
  avr_irq_t* irq = avr_iomem_getirq(avr.raw(), _twi->r_twcr, nullptr, AVR_IOMEM_IRQ_ALL);
  irq->flags &= static_cast<uint8_t>(~IRQ_FLAG_FILTERED);  // every write, even of the same value
  avr_irq_register_notify(
      irq, [](avr_irq_t*, uint32_t v, void* param) { static_cast<TwiSlaveDriver*>(param)->on_twcr_write(static_cast<uint8_t>(v)); },
      this);
}

uint8_t TwiSlaveDriver::own_address() const {
  if (!_twi) return 0;
  return static_cast<uint8_t>(_avr.raw()->data[_twi->r_twar] >> 1);
}

void TwiSlaveDriver::on_twcr_write(uint8_t v) {
  // simavr raises the IO-memory IRQ on reads too; only a store instruction (STS, ST, STD; TWCR
  // is beyond the OUT range) at the PC is a write.
  {
    avr_t* a = _avr.raw();
    const uint16_t op = static_cast<uint16_t>(a->flash[a->pc] | (a->flash[a->pc + 1] << 8));
    const bool store = (op & 0xFE00) == 0x9200 || (op & 0xD200) == 0x8200;
    if (!store) return;
  }
  _last_twcr = v;
  // simavr's own TWCR handler has just run and may have moved its slave state; keep it inert.
  if (_twi->state & TWI_COND_SLAVE) _twi->state = TWI_COND_SLAVE | TWI_COND_ADDR;
  if (!(v & 0x80)) return;  // TWINT not written: the clock stays stretched
  avr_t* a = _avr.raw();
  // Writing one clears TWINT on the chip; make sure the register says so.
  a->data[_twi->r_twcr] = static_cast<uint8_t>(a->data[_twi->r_twcr] & ~0x80);
  if (!_waiting) return;
  _waiting = false;
  ++_wait_gen;
  auto next = std::move(_next);
  _next = nullptr;
  // Continue outside simavr's IO write callback.
  _avr.at(_avr.cycle(), std::move(next));
}

void TwiSlaveDriver::submit(SlaveTransfer t) {
  _queue.push_back(std::move(t));
  if (!_active) _avr.after_us(1.0, [this] { begin(); });
}

void TwiSlaveDriver::submit_marker(std::function<void()> fn) {
  SlaveTransfer t;
  t.marker = std::move(fn);
  submit(std::move(t));
}

void TwiSlaveDriver::begin() {
  if (_active || _queue.empty() || !_twi) return;
  if (_queue.front().marker) {
    auto fn = std::move(_queue.front().marker);
    _queue.pop_front();
    fn();
    if (!_queue.empty()) _avr.after_us(1.0, [this] { begin(); });
    return;
  }
  avr_t* a = _avr.raw();
  const bool enabled = avr_regbit_get(a, _twi->twen) != 0;
  if (_bus && _bus->master_busy()) {
    // The AVR is mastering the bus (LCD): a real master would lose arbitration and retry later.
    ++_stats.deferred;
    _avr.after_us(100.0, [this] { begin(); });
    return;
  }
  _cur = std::move(_queue.front());
  _queue.pop_front();
  _active = true;
  _last_twcr = a->data[_twi->r_twcr];
  if (!enabled || own_address() == 0 || !twea()) {
    // Not listening (before the TWI is set up, or TWEA off): the address is not acknowledged.
    ++_stats.nacks;
    _avr.after_us(_byte_us, [this] { finish(false); });
    return;
  }
  const uint8_t addr7 = own_address();
  _avr.after_us(_byte_us + 5.0, [this, addr7] {
    // Keep simavr's own slave state machine inert: addressed slave, no timers of its own.
    _twi->state = TWI_COND_SLAVE | TWI_COND_ADDR;
    _twi->peer_addr = static_cast<uint8_t>((addr7 << 1) | (_cur.read ? 1 : 0));
    if (_cur.read) {
      _cur.bytes.clear();
      set_state(kStAddrAck);
      wait_serviced([this] { step_read(0); });
    } else {
      set_state(kSrAddrAck);
      wait_serviced([this] { step_write(0); });
    }
  });
}

void TwiSlaveDriver::set_state(uint8_t twsr) {
  avr_t* a = _avr.raw();
  a->data[_twi->r_twsr] = static_cast<uint8_t>((twsr & 0xF8) | (a->data[_twi->r_twsr] & 0x03));
  _wait_start = _avr.cycle();
  avr_raise_interrupt(a, &_twi->twi);
}

void TwiSlaveDriver::wait_serviced(std::function<void()> next) {
  _waiting = true;
  _next = std::move(next);
  const uint32_t gen = _wait_gen;
  _avr.after_us(kServiceTimeoutUs, [this, gen] {
    if (!_waiting || gen != _wait_gen) return;
    if (getenv("HARNESS_TWI_DEBUG")) {
      avr_t* a = _avr.raw();
      fprintf(stderr, "twi timeout t=%.1f ms TWCR=%02x TWSR=%02x TWAR=%02x TWDR=%02x pending=%d state=%02x I=%d\n",
              _avr.now_us() / 1000.0, a->data[_twi->r_twcr], a->data[_twi->r_twsr], a->data[_twi->r_twar],
              a->data[_twi->r_twdr], _twi->twi.pending, _twi->state, a->sreg[7]);
    }
    _waiting = false;
    _next = nullptr;
    ++_stats.timeouts;
    finish(false);
  });
}

void TwiSlaveDriver::step_write(size_t i) {
  if (i >= _cur.bytes.size()) {
    _avr.after_us(10.0, [this] {  // STOP condition
      set_state(kSrStop);
      wait_serviced([this] {
        ++_stats.writes_ok;
        finish(true);
      });
    });
    return;
  }
  const bool ack = twea();  // the slave acknowledges the next byte only with TWEA set
  _avr.after_us(_byte_us, [this, i, ack] {
    _avr.raw()->data[_twi->r_twdr] = _cur.bytes[i];
    set_state(ack ? kSrDataAck : kSrDataNack);
    wait_serviced([this, i, ack] {
      if (!ack) {
        ++_stats.nacks;
        finish(false);
        return;
      }
      step_write(i + 1);
    });
  });
}

void TwiSlaveDriver::step_read(size_t i) {
  // The firmware has loaded TWDR with byte i and set TWEA if it has more after it.
  const bool more = twea();
  _cur.bytes.push_back(_avr.raw()->data[_twi->r_twdr]);
  const bool want_more = i + 1 < _cur.read_len;
  if (!want_more || !more) {
    // Master NACKs its last byte; or the slave said this was its last (TWEA = 0): the slave
    // leaves the bus and the master reads the idle bus (0xFF) for the rest.
    _avr.after_us(_byte_us, [this, want_more] {
      set_state(want_more ? kStLastDataAck : kStDataNack);
      wait_serviced([this] {
        while (_cur.bytes.size() < _cur.read_len) _cur.bytes.push_back(0xFF);
        ++_stats.reads_ok;
        finish(true);
      });
    });
    return;
  }
  _avr.after_us(_byte_us, [this, i] {
    set_state(kStDataAck);
    wait_serviced([this, i] { step_read(i + 1); });
  });
}

void TwiSlaveDriver::finish(bool ok) {
  if (_twi) {
    // Between transfers simavr's state stays "addressed slave": its TWCR handler then neither
    // starts a bogus master transfer (state 0 + a TWDR write does) nor arms timers of its own.
    // An AVR master transfer (TWSTA) resets it, and TwiBus sees that transfer normally.
    _twi->state = TWI_COND_SLAVE | TWI_COND_ADDR;
  }
  _active = false;
  SlaveTransfer done = std::move(_cur);
  _cur = SlaveTransfer{};
  if (done.done) done.done(done, ok);
  if (!_queue.empty()) _avr.after_us(20.0, [this] { begin(); });
}

}  // namespace harness
