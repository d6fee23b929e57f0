// SPDX-License-Identifier: MIT
#pragma once
// One simulated ATmega2560 (libsimavr 1.6) with what every emulated peripheral needs: an event
// scheduler on the cycle clock, Arduino pin numbers, the GPIOR0 timing markers, the stack
// high-water mark, and the UART byte streams.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

extern "C" {
#include <simavr/sim_avr.h>
#include <simavr/sim_irq.h>
#include <simavr/sim_interrupts.h>
}

namespace harness {

/// Port letter and bit of an Arduino Mega pin number.
struct MegaPin {
  char port{0};
  uint8_t bit{0};
};
/// Arduino Mega 2560 pin -> port/bit (variants/mega/pins_arduino.h); port 0 for an unknown pin.
MegaPin mega_pin(int arduino_pin);
/// "D22" / "A3" / "22" -> Arduino pin number; -1 when not a pin.
int parse_pin(const std::string& text);

/// Statistics of one marker bit: time spent high per pulse and the period between rising edges.
struct MarkerStats {
  uint64_t count{0};            ///< completed high pulses
  uint64_t first_rise{0};       ///< cycle of the first counted rising edge (0 = never)
  uint64_t first_any_rise{0};   ///< cycle of the very first rising edge, warm-up included
  uint64_t last_rise{0};
  uint64_t rise_count{0};
  uint64_t high_sum{0};
  uint64_t high_max{0};
  uint64_t high_max_at{0};      ///< cycle at which the worst pulse started
  uint64_t period_max{0};       ///< longest time between two rising edges
  uint64_t period_sum{0};
  uint64_t open_since{0};       ///< rising edge of the pulse in progress (0 = low)
  std::vector<uint32_t> highs;  ///< every counted pulse [cycles], for percentiles
  /// Pulses whose rising edge is before ignore_before (warm-up) or at/after ignore_from (the
  /// harness's own console queries at the end) are not counted.
  uint64_t ignore_before{0};
  uint64_t ignore_from{UINT64_MAX};
  void rise(uint64_t c);
  void fall(uint64_t c);
};

class Avr {
 public:
  Avr() = default;
  Avr(const Avr&) = delete;
  Avr& operator=(const Avr&) = delete;
  ~Avr();

  /// Load an ELF for the ATmega2560 at freq_hz; false (message on stderr) on failure.
  bool load(const std::string& elf_path, uint32_t freq_hz);
  avr_t* raw() const { return _avr; }
  uint32_t freq() const { return _freq; }
  uint64_t cycle() const { return _avr->cycle; }
  /// Simulated time since reset [us].
  double now_us() const { return static_cast<double>(_avr->cycle) * 1e6 / _freq; }
  uint64_t us_to_cycles(double us) const { return static_cast<uint64_t>(us * _freq / 1e6 + 0.5); }

  /// Run until cycle `end` (or the CPU stops); returns false when it crashed / stopped early.
  bool run_until(uint64_t end);
  /// State name of the CPU after run_until ("running", "done", "crashed", ...).
  std::string state_name() const;

  // ---- events ----------------------------------------------------------------------------------
  /// Call fn at absolute cycle `when` (now if in the past). Events at the same cycle run in order.
  void at(uint64_t when, std::function<void()> fn);
  void after_us(double us, std::function<void()> fn) { at(cycle() + us_to_cycles(us), std::move(fn)); }

  // ---- pins ------------------------------------------------------------------------------------
  avr_irq_t* pin_irq(int arduino_pin) const;
  /// Drive an input pin from outside (a sensor output); ignored when the pin is unknown.
  void drive(int arduino_pin, bool high);
  /// Output level the firmware sets on a pin (PORT bit; for an input, the PORT bit is the pull-up).
  bool port_bit(int arduino_pin) const;
  /// Pin configured as output (DDR bit).
  bool is_output(int arduino_pin) const;
  /// Pin-change interrupts PCINT1 (PE0, PJ0..PJ6) and PCINT2 (PK0..PK7), which simavr 1.6's
  /// ATmega2560 core does not model (it has PCINT0 on port B only): the harness registers the two
  /// vectors and raises them on any change of an enabled pin, as the chip does.
  void emulate_pcint_jk();
  uint64_t pcint_raised(int n) const { return _pcint_raised[n & 3]; }
  /// simavr 1.6 completes every SPI byte 100 us after SPDR is written, whatever the SPI clock
  /// (an 8 MHz SD card transfer would run 100 times too slow). This re-times each byte to 8 SCK
  /// periods of the clock SPCR/SPSR select, as on the chip.
  void fix_spi_timing();
  uint64_t spi_bytes_retimed() const { return _spi_retimed; }
  /// Call fn(level) whenever the firmware changes the pin's output level.
  void on_pin_change(int arduino_pin, std::function<void(bool)> fn);

  // ---- memory, symbols ---------------------------------------------------------------------------
  uint8_t data(uint16_t addr) const { return _avr->data[addr]; }
  /// Address of an ELF symbol (data addresses without the 0x800000 offset); -1 if absent.
  int64_t symbol(const std::string& name) const;
  uint16_t ramend() const { return _avr->ramend; }
  uint16_t sp() const { return static_cast<uint16_t>(_avr->data[0x5D] | (_avr->data[0x5E] << 8)); }
  /// Fill SRAM from `from` to RAMEND with 0xAA (before the firmware runs).
  void paint_ram(uint16_t from);
  /// Lowest SP seen so far (sampled after every instruction).
  uint16_t sp_min() const { return _sp_min; }
  /// Lowest SRAM address in [from, RAMEND] that is not 0xAA any more (RAMEND + 1 if none).
  uint16_t first_unpainted(uint16_t from) const;
  /// Times the CPU restarted at the reset vector after boot (watchdog, jump to 0).
  uint32_t resets() const { return _resets; }
  /// Cycle of the last reset (0 = power-on).
  uint64_t last_reset_cycle() const { return _last_reset_cycle; }
  /// Called after a reset with the reset count (the harness re-paints RAM, re-arms devices).
  std::function<void()> on_reset;

  // ---- timing markers (GPIOR0 bit n, or a pin) ----------------------------------------------------
  void watch_gpior0();
  void watch_marker_pin(int bit, int arduino_pin);
  MarkerStats& marker(int bit) { return _markers[bit & 7]; }
  /// Called on every change of a marker bit (bit, new level), after the statistics.
  std::function<void(int, bool)> on_marker;
  /// Raw GPIOR0 writes seen.
  uint64_t gpior0_writes() const { return _gpior0_writes; }

  // ---- profile: where the worst pulse of each marker spent its time ------------------------------
  /// Sample the PC every `every` instructions while GPIOR0 bit 0 or 1 is high.
  void enable_profile(uint32_t every) { _prof_every = every; }
  /// Functions (ELF symbols) of the samples taken in the worst pulse of marker bit b (0/1), or in
  /// all its pulses, by share of samples, largest first.
  std::vector<std::pair<std::string, double>> profile(int b, bool worst_only, size_t n) const;
  /// Inclusive profile: share of the samples of marker bit b's worst pulse (or all pulses) spent
  /// inside each function, callees included (a shadow call stack follows CALL/RET/interrupts).
  std::vector<std::pair<std::string, double>> inclusive_profile(int b, bool worst_only, size_t n) const;

  // ---- UARTs -----------------------------------------------------------------------------------
  /// Stop simavr printing UART n on stdout and collect its bytes instead.
  void capture_uart(char n);
  const std::string& uart_text(char n) { return _uart_out[n]; }
  /// Call fn(byte) for each byte the firmware sends on UART n (after capture_uart).
  void on_uart_byte(char n, std::function<void(uint8_t)> fn) { _uart_cb[n].push_back(std::move(fn)); }
  /// Queue bytes for the firmware's receiver, paced at the baud rate the firmware configured.
  void uart_send(char n, const std::string& bytes);
  /// Bytes dropped because the receiver was disabled or its FIFO was full.
  uint64_t uart_dropped(char n) { return _uart_dropped[n]; }
  /// Baud rate the firmware configured on UART n (0 if the UART is off).
  uint32_t uart_baud(char n) const;

 private:
  static avr_cycle_count_t dispatch(avr_t* avr, avr_cycle_count_t when, void* param);
  void rearm();
  void marker_write(uint8_t v);
  void uart_pump(char n);

  avr_t* _avr{nullptr};
  uint32_t _freq{16000000};
  std::vector<std::pair<std::string, uint32_t>> _symbols;
  std::multimap<uint64_t, std::function<void()>> _events;
  bool _in_dispatch{false};
  uint64_t _armed_at{0};
  uint16_t _sp_min{0xFFFF};
  uint32_t _resets{0};
  uint64_t _last_reset_cycle{0};
  MarkerStats _markers[8];
  uint32_t _prof_every{0};
  uint32_t _prof_count{0};
  std::vector<uint32_t> _prof_cur[2], _prof_worst[2], _prof_all[2];
  std::vector<std::pair<uint32_t, std::string>> _text_symbols;
  int symbol_index(uint32_t pc) const;
  void sample_inclusive(int b);
  std::vector<std::pair<int, uint16_t>> _shadow;  // active call frames: symbol index, SP after the push
  std::vector<uint32_t> _stamp;         // last sample id that counted a symbol
  uint32_t _sample_id{0};
  std::vector<uint32_t> _inc_cur[2], _inc_worst[2], _inc_all[2];  // per symbol index
  std::vector<int> _inc_touched[2];
  uint64_t _inc_cur_n[2]{}, _inc_worst_n[2]{}, _inc_all_n[2]{};
  uint8_t _gpior0{0};
  uint64_t _gpior0_writes{0};
  std::map<char, std::string> _uart_out;
  std::map<char, std::vector<std::function<void(uint8_t)>>> _uart_cb;
  std::map<char, std::string> _uart_in;
  std::map<char, bool> _uart_pumping;
  std::map<char, uint64_t> _uart_dropped;
  std::map<int, std::vector<std::function<void(bool)>>> _pin_cb;
  std::map<char, std::pair<uint8_t, uint8_t>> _external;
  avr_int_vector_t* _pcint_vec[3]{};
  uint64_t _pcint_raised[4]{};
  void* _spi{nullptr};
  uint64_t _spi_retimed{0};  // per port: driven mask, level
};

}  // namespace harness
