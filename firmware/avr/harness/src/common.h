// SPDX-License-Identifier: MIT
#pragma once
// Options, the per-board run and the report pieces both boards share.
#include <cstdint>
#include <string>
#include <vector>

#include "avr_sim.h"
#include "json.h"
#include "pins.h"

namespace harness {

struct Options {
  std::string board;        ///< "sensor" or "motor"
  std::string elf;
  std::string pins_header;
  PinMap pins;
  double seconds{5.0};
  uint32_t freq_hz{16000000};
  bool selftest{false};     ///< the harness's own test firmware: lighter expectations
  std::string compass{"hmc"};  ///< hmc | qmc | none
  bool gyro{true};
  std::string sd{"none"};   ///< none | sdhc | sdsc
  std::string sd_image;     ///< FAT image the card holds (copied; the file itself is not changed)
  std::string sd_out;       ///< where to write the card image after the run
  double sd_busy_us{800.0};
  uint32_t sd_slow_every{100};
  double sd_slow_us{8000.0};
  std::string link{"auto"}; ///< auto | i2c | uart
  uint32_t bus_hz{100000};
  uint8_t lcd_addr{0x27};
  std::vector<std::string> commands;  ///< serial command lines sent to the board at boot
  double commands_at_s{0.15};
  double still_s{1.5};      ///< sensor board: robot stands still this long (gyro calibration)
  double v_left_m_s{0.30};
  double v_right_m_s{0.24};
  double warmup_s{0.5};     ///< loop / step statistics ignore the first warmup_s
  uint64_t seed{12345};
  std::string trace_frames; ///< CSV of every frame exchanged (optional)
  bool lockstep{false};     ///< motor board: next frame only after the board handled the last
  /// Motor board: obstacle circles "x,y,r;x,y,r..." [m] instead of the default two (e.g. a wall
  /// across the path, so that the guidance escapes: its costliest steps).
  std::string obstacles;
};

/// A list of pass/fail checks with one-line details.
class Checks {
 public:
  void add(const std::string& name, bool ok, const std::string& detail) {
    Json c = Json::object();
    c["name"] = name;
    c["ok"] = ok;
    c["detail"] = detail;
    _list.push(std::move(c));
    if (!ok) ++_failed;
  }
  int failed() const { return _failed; }
  Json json() const { return _list; }

 private:
  Json _list = Json::array();
  int _failed{0};
};

// ---- the steps both board runs take ----

/// Loads opt.elf and arms what every run uses: RAM painted from the heap start for the stack
/// report (again after each reset), the GPIOR0 markers, the pin-change interrupts on J and K, PC
/// profiling, and the console UART (0). False if the ELF does not load; *paint_from is the first
/// painted address.
bool start_board(Avr& avr, const Options& opt, uint16_t* paint_from);
/// Sends opt.commands to the console at opt.commands_at_s, followed by "link uart" and "reboot"
/// when opt.link is "uart" (a stored HAL setting the board applies at boot). Returns how many
/// resets the commands ask for.
uint32_t schedule_board_commands(Avr& avr, const Options& opt);
/// Runs the board to opt.seconds. 0.25 s before the end (at 0.2 s at the earliest) it asks the
/// board for its own counters (console "status"); the loop / step statistics leave out the warm-up
/// and everything from that query on. *query_at (if not null) is the query's cycle; false if the
/// CPU stopped.
bool run_board(Avr& avr, const Options& opt, uint64_t* query_at);
/// The report's first fields: board, cpu_state, resets, boot_ms, timing, stack.
void report_board(Json& report, Avr& avr, const Options& opt, const char* board, uint16_t paint_from);
/// The report's last fields: console tail, the board's "status" line, the checks. Returns the exit
/// code: 1 if a check failed, else 0.
int finish_report(Json& report, Avr& avr, const Checks& checks);

/// Common part of the report: timing markers, stack, resets, console.
Json timing_json(Avr& avr, const Options& opt);
Json stack_json(Avr& avr, uint16_t paint_from);
/// Last `max_chars` of a UART's text, control characters kept as escapes.
std::string tail(const std::string& s, size_t max_chars);
/// The last "status ..." line of a console as {word: number} pairs (words without a number
/// are kept as strings).
Json parse_status_line(const std::string& console);
/// C++ symbol name without its argument list.
std::string demangle(const std::string& name);
/// Angle wrapped to (-pi, pi] [rad].
double wrap(double a);
std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));

/// A UART named by a role: the header may give 2, '2' or "Serial2"-style numbers; '0'..'3'.
char uart_role(const PinMap& pins, const std::string& role, char fallback);

int run_sensor_board(const Options& opt, Json& report);
int run_motor_board(const Options& opt, Json& report);

}  // namespace harness
