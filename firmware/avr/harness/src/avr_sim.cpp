// SPDX-License-Identifier: MIT
#include "avr_sim.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>

extern "C" {
#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_cycle_timers.h>
#include <simavr/sim_io.h>
}

namespace harness {
namespace {

// variants/mega/pins_arduino.h, digital_pin_to_port_PGM / digital_pin_to_bit_mask_PGM (pins 0..69).
const char kPorts[] =
    "EEEEGEHHHHBBBBJJHHDDDDAAAAAAAACCCCCCCCDGGGLLLLLLLLBBBBFFFFFFFFKKKKKKKK";
const uint8_t kBits[] = {0, 1, 4, 5, 5, 3, 3, 4, 5, 6, 4, 5, 6, 7, 1, 0, 1, 0, 3, 2, 1, 0, 0, 1,
                         2, 3, 4, 5, 6, 7, 7, 6, 5, 4, 3, 2, 1, 0, 7, 2, 1, 0, 7, 6, 5, 4, 3, 2,
                         1, 0, 3, 2, 1, 0, 0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7};
static_assert(sizeof(kBits) == 70, "70 Mega pins");

// Data-space addresses of PORTx / DDRx (PINx = DDRx - 1) on the ATmega2560.
uint16_t port_reg(char port) {
  switch (port) {
    case 'A': return 0x22;
    case 'B': return 0x25;
    case 'C': return 0x28;
    case 'D': return 0x2B;
    case 'E': return 0x2E;
    case 'F': return 0x31;
    case 'G': return 0x34;
    case 'H': return 0x102;
    case 'J': return 0x105;
    case 'K': return 0x108;
    case 'L': return 0x10B;
    default: return 0;
  }
}

// UCSRnA of each USART (UCSRnB = +1, UBRRnL = +4, UBRRnH = +5).
uint16_t uart_base(char n) {
  switch (n) {
    case '0': return 0xC0;
    case '1': return 0xC8;
    case '2': return 0xD0;
    case '3': return 0x130;
    default: return 0;
  }
}

struct PinCtx {
  Avr* avr;
  int pin;
};
struct UartCtx {
  Avr* avr;
  char n;
};

}  // namespace

MegaPin mega_pin(int p) {
  if (p < 0 || p >= 70) return MegaPin{};
  return MegaPin{kPorts[p], kBits[p]};
}

int parse_pin(const std::string& text) {
  if (text.empty()) return -1;
  size_t i = 0;
  int base = 0;
  if (text[0] == 'A' || text[0] == 'a') {
    base = 54;
    i = 1;
  } else if (text[0] == 'D' || text[0] == 'd') {
    i = 1;
  }
  if (i >= text.size()) return -1;
  int v = 0;
  for (; i < text.size(); ++i) {
    if (!isdigit(static_cast<unsigned char>(text[i]))) return -1;
    v = v * 10 + (text[i] - '0');
  }
  v += base;
  return v < 70 ? v : -1;
}

void MarkerStats::rise(uint64_t c) {
  if (first_any_rise == 0) first_any_rise = c;
  if (c < ignore_before || c >= ignore_from) return;
  if (first_rise == 0) first_rise = c;
  if (last_rise != 0) {
    const uint64_t p = c - last_rise;
    period_sum += p;
    if (p > period_max) period_max = p;
  }
  last_rise = c;
  ++rise_count;
  open_since = c;
}

void MarkerStats::fall(uint64_t c) {
  if (open_since == 0) return;
  const uint64_t h = c - open_since;
  high_sum += h;
  highs.push_back(static_cast<uint32_t>(h < UINT32_MAX ? h : UINT32_MAX));
  if (h > high_max) {
    high_max = h;
    high_max_at = open_since;
  }
  ++count;
  open_since = 0;
}

Avr::~Avr() {
  // simavr 1.6 has no clean teardown for an avr_t with registered IRQs; the process exits anyway.
}

namespace {
// simavr's symbol list carries no types: leave out the linker's absolute symbols (__SREG__,
// __DATA_REGION_LENGTH__, __data_load_start, ...), whose values can fall inside .text and would
// take a real function's profile samples.
bool is_code_symbol(const char* name) {
  const size_t n = strlen(name);
  if (n > 4 && name[0] == '_' && name[1] == '_' && name[n - 1] == '_' && name[n - 2] == '_') return false;
  return strncmp(name, "__data_load_", 12) != 0;
}
}  // namespace

bool Avr::load(const std::string& path, uint32_t freq_hz) {
  elf_firmware_t fw;
  memset(&fw, 0, sizeof(fw));
  if (elf_read_firmware(path.c_str(), &fw) != 0) {
    fprintf(stderr, "harness: cannot read ELF %s\n", path.c_str());
    return false;
  }
  _avr = avr_make_mcu_by_name("atmega2560");
  if (!_avr) return false;
  avr_init(_avr);
  _freq = freq_hz;
  fw.frequency = freq_hz;
  fw.vcc = fw.avcc = fw.aref = 5000;
  avr_load_firmware(_avr, &fw);
  _avr->frequency = freq_hz;
  _avr->log = 0;
  // The default sleep callback usleep()s in real time while the AVR sleeps.
  _avr->sleep = [](avr_t*, avr_cycle_count_t) {};
#if ELF_SYMBOLS
  for (uint32_t i = 0; i < fw.symbolcount; ++i) {
    _symbols.emplace_back(fw.symbol[i]->symbol, fw.symbol[i]->addr);
    if (fw.symbol[i]->addr < 0x800000u && is_code_symbol(fw.symbol[i]->symbol)) {
      _text_symbols.emplace_back(fw.symbol[i]->addr, fw.symbol[i]->symbol);
    }
  }
  std::sort(_text_symbols.begin(), _text_symbols.end());
#endif
  _sp_min = sp();
  return true;
}

int64_t Avr::symbol(const std::string& name) const {
  for (const auto& s : _symbols) {
    if (s.first == name) return s.second >= 0x800000u ? s.second - 0x800000u : s.second;
  }
  return -1;
}

std::string Avr::state_name() const {
  switch (_avr->state) {
    case cpu_Limbo: return "limbo";
    case cpu_Stopped: return "stopped";
    case cpu_Running: return "running";
    case cpu_Sleeping: return "sleeping";
    case cpu_Step: return "step";
    case cpu_StepDone: return "step_done";
    case cpu_Done: return "done";
    case cpu_Crashed: return "crashed";
    default: return "unknown";
  }
}

bool Avr::run_until(uint64_t end) {
  avr_t* a = _avr;
  uint16_t sp_before = sp();
  (void)sp_before;
  while (a->cycle < end) {
    uint16_t op = 0, op2 = 0;
    const uint32_t pc_before = a->pc;
    if (_prof_every) {
      op = static_cast<uint16_t>(a->flash[pc_before] | (a->flash[pc_before + 1] << 8));
      op2 = static_cast<uint16_t>(a->flash[pc_before + 2] | (a->flash[pc_before + 3] << 8));
    }
    const int st = avr_run(a);
    if (st == cpu_Done || st == cpu_Crashed || st == cpu_Stopped) return false;
    const uint16_t s = static_cast<uint16_t>(a->data[0x5D] | (a->data[0x5E] << 8));
    if (s < _sp_min) _sp_min = s;
    if (_prof_every) {
      // Shadow call stack. A step is one instruction and, after it, possibly an interrupt entry
      // (PC lands in the vector table, 0x00..0xE3 on the ATmega2560). CALL (1001 010k kkkk 111k),
      // RCALL (1101 kkkk), ICALL/EICALL push a frame for their target; RET/RETI pop one.
      const bool call = (op & 0xFE0E) == 0x940E || (op & 0xF000) == 0xD000 || op == 0x9509 || op == 0x9519;
      const bool ret = op == 0x9508 || op == 0x9518;
      const bool irq = a->pc < 0xE4 && a->pc != 0;
      (void)ret;
      // A frame ends when the stack pointer rises above the return address it pushed (RET,
      // RETI, or any other way the stack unwinds).
      while (!_shadow.empty() && s > _shadow.back().second) _shadow.pop_back();
      if (call) {
        uint32_t target = a->pc;
        if (irq) {
          if ((op & 0xFE0E) == 0x940E) {
            target = ((((op & 0x01F0u) >> 3) | (op & 1u)) << 16 | op2) * 2u;
          } else if ((op & 0xF000) == 0xD000) {
            const int k = (op & 0x0800) ? static_cast<int>(op & 0x0FFF) - 4096 : static_cast<int>(op & 0x0FFF);
            target = static_cast<uint32_t>(static_cast<int>(pc_before) + 2 + 2 * k);
          } else {
            target = (static_cast<uint32_t>(a->data[30]) | (static_cast<uint32_t>(a->data[31]) << 8)) * 2u;
          }
        }
        if (_shadow.size() < 256) _shadow.emplace_back(symbol_index(target), irq ? static_cast<uint16_t>(s + 3) : s);
      }
      if (irq && _shadow.size() < 256) _shadow.emplace_back(symbol_index(a->pc), s);
      sp_before = s;
      if ((_gpior0 & 3) && ++_prof_count >= _prof_every) {
        _prof_count = 0;
        if (_gpior0 & 1) {
          _prof_cur[0].push_back(a->pc);
          sample_inclusive(0);
        }
        if (_gpior0 & 2) {
          _prof_cur[1].push_back(a->pc);
          sample_inclusive(1);
        }
      }
    }
    if (a->pc == 0 && a->cycle > 16) {
      // Back at the reset vector: simavr's reset cleared SRAM and every IO module.
      ++_resets;
      _last_reset_cycle = a->cycle;
      _sp_min = sp();
      _shadow.clear();
      sp_before = sp();
      _armed_at = 0;  // simavr's reset dropped every cycle timer
      rearm();
      // The reset zeroed the PIN registers too; the levels the harness drives are still there.
      for (const auto& e : _external) {
        const uint16_t pin_reg = static_cast<uint16_t>(port_reg(e.first) - 2);
        a->data[pin_reg] = static_cast<uint8_t>((a->data[pin_reg] & ~e.second.first) | (e.second.second & e.second.first));
      }
      if (on_reset) on_reset();
      avr_run(a);  // leave the reset vector so the next check does not count it again
    }
  }
  return true;
}

// ---- events --------------------------------------------------------------------------------------

avr_cycle_count_t Avr::dispatch(avr_t* avr, avr_cycle_count_t when, void* param) {
  Avr* self = static_cast<Avr*>(param);
  (void)when;
  self->_in_dispatch = true;
  while (!self->_events.empty() && self->_events.begin()->first <= avr->cycle) {
    auto fn = std::move(self->_events.begin()->second);
    self->_events.erase(self->_events.begin());
    fn();
  }
  self->_in_dispatch = false;
  if (self->_events.empty()) {
    self->_armed_at = 0;
    return 0;
  }
  uint64_t next = self->_events.begin()->first;
  if (next <= avr->cycle) next = avr->cycle + 1;
  self->_armed_at = next;
  return next;
}

void Avr::rearm() {
  if (_in_dispatch || _events.empty()) return;
  const uint64_t head = _events.begin()->first;
  if (_armed_at != 0 && _armed_at <= head) return;
  const uint64_t now = _avr->cycle;
  const uint64_t rel = head > now ? head - now : 1;
  avr_cycle_timer_register(_avr, rel, &Avr::dispatch, this);
  _armed_at = now + rel;
}

void Avr::at(uint64_t when, std::function<void()> fn) {
  _events.emplace(when, std::move(fn));
  rearm();
}

// ---- pins ----------------------------------------------------------------------------------------

avr_irq_t* Avr::pin_irq(int p) const {
  const MegaPin m = mega_pin(p);
  if (!m.port) return nullptr;
  return avr_io_getirq(_avr, AVR_IOCTL_IOPORT_GETIRQ(m.port), m.bit);
}

void Avr::drive(int p, bool high) {
  avr_irq_t* irq = pin_irq(p);
  if (!irq) return;
  // Make the level stick: simavr re-raises every input pin with its PORT (pull-up) bit on each
  // PORT/DDR write unless the pin has an "external" value, so register it as one.
  const MegaPin m = mega_pin(p);
  auto& ext = _external[m.port];
  ext.first |= static_cast<uint8_t>(1u << m.bit);
  if (high) {
    ext.second |= static_cast<uint8_t>(1u << m.bit);
  } else {
    ext.second &= static_cast<uint8_t>(~(1u << m.bit));
  }
  avr_ioport_external_t e;
  e.name = static_cast<unsigned char>(m.port);
  e.mask = ext.first;
  e.value = ext.second;
  avr_ioctl(_avr, AVR_IOCTL_IOPORT_SET_EXTERNAL(m.port), &e);
  avr_raise_irq(irq, high ? 1 : 0);
}

bool Avr::port_bit(int p) const {
  const MegaPin m = mega_pin(p);
  if (!m.port) return false;
  return (_avr->data[port_reg(m.port)] >> m.bit) & 1;
}

bool Avr::is_output(int p) const {
  const MegaPin m = mega_pin(p);
  if (!m.port) return false;
  return (_avr->data[port_reg(m.port) - 1] >> m.bit) & 1;
}

void Avr::on_pin_change(int p, std::function<void(bool)> fn) {
  avr_irq_t* irq = pin_irq(p);
  if (!irq) return;
  auto& list = _pin_cb[p];
  if (list.empty()) {
    auto* ctx = new PinCtx{this, p};
    avr_irq_register_notify(
        irq,
        [](avr_irq_t*, uint32_t value, void* param) {
          auto* c = static_cast<PinCtx*>(param);
          // The IRQ also fires when the harness drives an input: only outputs are the firmware's.
          if (!c->avr->is_output(c->pin)) return;
          for (auto& f : c->avr->_pin_cb[c->pin]) f(value != 0);
        },
        ctx);
  }
  list.push_back(std::move(fn));
}

void Avr::emulate_pcint_jk() {
  // Vector numbers and registers of the ATmega2560: PCINT1_vect 10, PCINT2_vect 11; PCICR 0x68
  // (PCIE1 bit 1, PCIE2 bit 2), PCIFR 0x3B (PCIF1, PCIF2), PCMSK1 0x6C, PCMSK2 0x6D.
  struct Src {
    char port;
    uint8_t bit;
    int n;
    uint8_t mask_bit;
  };
  static const Src kSrc[] = {{'E', 0, 1, 0}, {'J', 0, 1, 1}, {'J', 1, 1, 2}, {'J', 2, 1, 3}, {'J', 3, 1, 4},
                             {'J', 4, 1, 5}, {'J', 5, 1, 6}, {'J', 6, 1, 7}, {'K', 0, 2, 0}, {'K', 1, 2, 1},
                             {'K', 2, 2, 2}, {'K', 3, 2, 3}, {'K', 4, 2, 4}, {'K', 5, 2, 5}, {'K', 6, 2, 6},
                             {'K', 7, 2, 7}};
  for (int n = 1; n <= 2; ++n) {
    auto* v = new avr_int_vector_t();
    v->enable.reg = 0x68;
    v->enable.bit = static_cast<uint8_t>(n);
    v->enable.mask = 1;
    v->raised.reg = 0x3B;
    v->raised.bit = static_cast<uint8_t>(n);
    v->raised.mask = 1;
    v->vector = static_cast<uint8_t>(9 + n);
    avr_register_vector(_avr, v);
    _pcint_vec[n] = v;
  }
  struct Ctx {
    Avr* avr;
    int n;
    uint8_t mask_bit;
  };
  for (const auto& s : kSrc) {
    avr_irq_t* irq = avr_io_getirq(_avr, AVR_IOCTL_IOPORT_GETIRQ(s.port), s.bit);
    auto* ctx = new Ctx{this, s.n, s.mask_bit};
    avr_irq_register_notify(
        irq,
        [](avr_irq_t*, uint32_t, void* param) {
          auto* c = static_cast<Ctx*>(param);
          avr_t* a = c->avr->_avr;
          const uint8_t pcmsk = a->data[c->n == 1 ? 0x6C : 0x6D];
          if (!(pcmsk & (1u << c->mask_bit))) return;
          ++c->avr->_pcint_raised[c->n];
          avr_raise_interrupt(a, c->avr->_pcint_vec[c->n]);
        },
        ctx);
  }
}

void Avr::fix_spi_timing() {
  for (avr_io_t* io = _avr->io_port; io; io = io->next) {
    if (io->kind && strcmp(io->kind, "spi") == 0) _spi = io;
  }
  if (!_spi) return;
  avr_irq_t* irq = avr_iomem_getirq(_avr, 0x4E, nullptr, AVR_IOMEM_IRQ_ALL);  // SPDR
  irq->flags &= static_cast<uint8_t>(~IRQ_FLAG_FILTERED);
  avr_irq_register_notify(
      irq,
      [](avr_irq_t*, uint32_t, void* param) {
        Avr* self = static_cast<Avr*>(param);
        avr_t* a = self->_avr;
        // Only a write (OUT, STS, ST, STD) starts a transfer; the IRQ also fires on reads.
        const uint16_t op = static_cast<uint16_t>(a->flash[a->pc] | (a->flash[a->pc + 1] << 8));
        const bool store = (op & 0xF800) == 0xB800 || (op & 0xFE00) == 0x9200 || (op & 0xD200) == 0x8200;
        if (!store) return;
        for (avr_cycle_timer_slot_p t = a->cycle_timers.timer; t; t = t->next) {
          if (t->param != self->_spi) continue;
          const avr_cycle_timer_t fn = t->timer;
          static const int kDiv[4] = {4, 16, 64, 128};
          const uint8_t spcr = a->data[0x4C], spsr = a->data[0x4D];
          const int div = kDiv[spcr & 3] / ((spsr & 1) ? 2 : 1);
          avr_cycle_timer_cancel(a, fn, self->_spi);
          avr_cycle_timer_register(a, static_cast<avr_cycle_count_t>(8 * div), fn, self->_spi);
          ++self->_spi_retimed;
          break;
        }
      },
      this);
}

// ---- memory --------------------------------------------------------------------------------------

void Avr::paint_ram(uint16_t from) {
  for (uint32_t a = from; a <= _avr->ramend; ++a) _avr->data[a] = 0xAA;
}

uint16_t Avr::first_unpainted(uint16_t from) const {
  for (uint32_t a = from; a <= _avr->ramend; ++a) {
    if (_avr->data[a] != 0xAA) return static_cast<uint16_t>(a);
  }
  return static_cast<uint16_t>(_avr->ramend + 1);
}

int Avr::symbol_index(uint32_t pc) const {
  auto it = std::upper_bound(_text_symbols.begin(), _text_symbols.end(), std::make_pair(pc, std::string("\xff")));
  return it == _text_symbols.begin() ? -1 : static_cast<int>(std::prev(it) - _text_symbols.begin());
}

void Avr::sample_inclusive(int b) {
  const size_t n = _text_symbols.size();
  if (_inc_cur[b].size() != n) {
    _inc_cur[b].assign(n, 0);
    _inc_all[b].assign(n, 0);
    _stamp.assign(n, 0);
  }
  if (_stamp.size() != n) _stamp.assign(n, 0);
  ++_sample_id;
  ++_inc_cur_n[b];
  auto count = [&](int i) {
    if (i < 0 || _stamp[i] == _sample_id) return;
    _stamp[i] = _sample_id;
    if (_inc_cur[b][i]++ == 0) _inc_touched[b].push_back(i);
  };
  count(symbol_index(_avr->pc));
  for (const auto& f : _shadow) count(f.first);
}

std::vector<std::pair<std::string, double>> Avr::inclusive_profile(int b, bool worst_only, size_t n) const {
  const std::vector<uint32_t>& c = worst_only ? _inc_worst[b & 1] : _inc_all[b & 1];
  const uint64_t total = worst_only ? _inc_worst_n[b & 1] : _inc_all_n[b & 1];
  std::vector<std::pair<std::string, double>> out;
  for (size_t i = 0; i < c.size(); ++i) {
    if (c[i] && total) out.emplace_back(_text_symbols[i].second, static_cast<double>(c[i]) / total);
  }
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
  if (out.size() > n) out.resize(n);
  return out;
}

std::vector<std::pair<std::string, double>> Avr::profile(int b, bool worst_only, size_t n) const {
  const std::vector<uint32_t>& pcs = worst_only ? _prof_worst[b & 1] : _prof_all[b & 1];
  std::map<std::string, uint64_t> hist;
  for (uint32_t pc : pcs) {
    auto it = std::upper_bound(_text_symbols.begin(), _text_symbols.end(), std::make_pair(pc, std::string("\xff")));
    hist[it == _text_symbols.begin() ? std::string("?") : std::prev(it)->second]++;
  }
  std::vector<std::pair<std::string, double>> out;
  for (const auto& kv : hist) out.emplace_back(kv.first, pcs.empty() ? 0.0 : static_cast<double>(kv.second) / pcs.size());
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
  if (out.size() > n) out.resize(n);
  return out;
}

// ---- markers -------------------------------------------------------------------------------------

void Avr::marker_write(uint8_t v) {
  ++_gpior0_writes;
  const uint8_t changed = static_cast<uint8_t>(v ^ _gpior0);
  _gpior0 = v;
  if (!changed) return;
  const uint64_t c = _avr->cycle;
  for (int b = 0; b < 8; ++b) {
    if (!(changed & (1u << b))) continue;
    if (v & (1u << b)) {
      _markers[b].rise(c);
      if (b < 2) _prof_cur[b].clear();
    } else {
      const uint64_t started = _markers[b].open_since;
      _markers[b].fall(c);
      if (b < 2 && started != 0) {
        if (_markers[b].high_max_at == started) {
          _prof_worst[b] = _prof_cur[b];
          _inc_worst[b].assign(_inc_cur[b].size(), 0);
          for (int i : _inc_touched[b]) _inc_worst[b][i] = _inc_cur[b][i];
          _inc_worst_n[b] = _inc_cur_n[b];
        }
        for (int i : _inc_touched[b]) _inc_all[b][i] += _inc_cur[b][i];
        _inc_all_n[b] += _inc_cur_n[b];
        if (_prof_all[b].size() < (1u << 24)) _prof_all[b].insert(_prof_all[b].end(), _prof_cur[b].begin(), _prof_cur[b].end());
      }
      if (b < 2) _prof_cur[b].clear();
    }
    if (b < 2 && !_inc_cur[b].empty()) {
      for (int i : _inc_touched[b]) _inc_cur[b][i] = 0;
      _inc_touched[b].clear();
      _inc_cur_n[b] = 0;
    }
    if (on_marker) on_marker(b, (v >> b) & 1);
  }
}

void Avr::watch_gpior0() {
  avr_register_io_write(
      _avr, 0x3E,
      [](avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
        avr->data[addr] = v;
        static_cast<Avr*>(param)->marker_write(v);
      },
      this);
}

void Avr::watch_marker_pin(int bit, int p) {
  on_pin_change(p, [this, bit](bool level) {
    const uint64_t c = _avr->cycle;
    if (level) {
      _markers[bit].rise(c);
    } else {
      _markers[bit].fall(c);
    }
    if (on_marker) on_marker(bit, level);
  });
}

// ---- UARTs ---------------------------------------------------------------------------------------

void Avr::capture_uart(char n) {
  uint32_t flags = 0;
  avr_ioctl(_avr, AVR_IOCTL_UART_GET_FLAGS(n), &flags);
  flags &= ~AVR_UART_FLAG_STDIO;
  avr_ioctl(_avr, AVR_IOCTL_UART_SET_FLAGS(n), &flags);
  avr_irq_t* irq = avr_io_getirq(_avr, AVR_IOCTL_UART_GETIRQ(n), UART_IRQ_OUTPUT);
  auto* ctx = new UartCtx{this, n};
  avr_irq_register_notify(
      irq,
      [](avr_irq_t*, uint32_t value, void* param) {
        auto* c = static_cast<UartCtx*>(param);
        const uint8_t b = static_cast<uint8_t>(value);
        std::string& s = c->avr->_uart_out[c->n];
        if (s.size() < (1u << 20)) s.push_back(static_cast<char>(b));
        for (auto& f : c->avr->_uart_cb[c->n]) f(b);
      },
      ctx);
}

uint32_t Avr::uart_baud(char n) const {
  const uint16_t base = uart_base(n);
  if (!base) return 0;
  const uint8_t ucsrb = _avr->data[base + 1];
  if (!(ucsrb & (1u << 4))) return 0;  // RXEN off
  const uint16_t ubrr = static_cast<uint16_t>(_avr->data[base + 4] | ((_avr->data[base + 5] & 0x0F) << 8));
  const bool u2x = _avr->data[base] & (1u << 1);
  return static_cast<uint32_t>(_freq / ((u2x ? 8u : 16u) * (ubrr + 1u)));
}

void Avr::uart_send(char n, const std::string& bytes) {
  _uart_in[n] += bytes;
  if (!_uart_pumping[n]) {
    _uart_pumping[n] = true;
    at(cycle(), [this, n] { uart_pump(n); });
  }
}

void Avr::uart_pump(char n) {
  std::string& q = _uart_in[n];
  if (q.empty()) {
    _uart_pumping[n] = false;
    return;
  }
  const uint8_t b = static_cast<uint8_t>(q[0]);
  q.erase(0, 1);
  const uint32_t baud = uart_baud(n);
  if (baud == 0) {
    ++_uart_dropped[n];  // receiver off: the byte is lost on the wire, as on the real chip
    after_us(1e6 * 10.0 / 9600.0, [this, n] { uart_pump(n); });
    return;
  }
  avr_raise_irq(avr_io_getirq(_avr, AVR_IOCTL_UART_GETIRQ(n), UART_IRQ_INPUT), b);
  // One start bit, 8 data bits, one stop bit.
  after_us(1e6 * 10.0 / baud, [this, n] { uart_pump(n); });
}

}  // namespace harness
