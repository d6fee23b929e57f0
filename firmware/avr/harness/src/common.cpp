// SPDX-License-Identifier: MIT
#include "common.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cctype>
#include <cxxabi.h>

namespace harness {

std::string fmt(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  vsnprintf(buf, sizeof(buf), f, ap);
  va_end(ap);
  return buf;
}

char uart_role(const PinMap& pins, const std::string& role, char fallback) {
  const int v = pins.get(role, -1);
  if (v >= 0 && v <= 3) return static_cast<char>('0' + v);
  if (v >= '0' && v <= '3') return static_cast<char>(v);
  return fallback;
}

std::string tail(const std::string& s, size_t n) { return s.size() <= n ? s : s.substr(s.size() - n); }

double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

bool start_board(Avr& avr, const Options& opt, uint16_t* paint_from) {
  if (!avr.load(opt.elf, opt.freq_hz)) return false;
  int64_t heap = avr.symbol("__heap_start");
  if (heap < 0) heap = avr.symbol("__bss_end");
  const uint16_t from = static_cast<uint16_t>(heap > 0 ? heap : 0x200);
  avr.paint_ram(from);
  avr.on_reset = [&avr, from] { avr.paint_ram(from); };
  avr.watch_gpior0();
  avr.emulate_pcint_jk();
  avr.enable_profile(8);
  avr.capture_uart('0');
  *paint_from = from;
  return true;
}

uint32_t schedule_board_commands(Avr& avr, const Options& opt) {
  std::vector<std::string> board_commands = opt.commands;
  if (opt.link == "uart") {
    board_commands.push_back("link uart");
    board_commands.push_back("reboot");
  }
  uint32_t expected_resets = 0;
  for (const auto& c : board_commands) expected_resets += c == "reboot";
  if (!board_commands.empty()) {
    avr.at(avr.us_to_cycles(opt.commands_at_s * 1e6), [&avr, board_commands] {
      for (const auto& c : board_commands) avr.uart_send('0', c + "\n");
    });
  }
  return expected_resets;
}

bool run_board(Avr& avr, const Options& opt, uint64_t* query_at) {
  avr.marker(0).ignore_before = avr.us_to_cycles(opt.warmup_s * 1e6);
  avr.marker(1).ignore_before = avr.marker(0).ignore_before;
  // The loop that prints the answer to the query is not part of the timing statistics.
  const uint64_t at = avr.us_to_cycles(std::max(0.2, opt.seconds - 0.25) * 1e6);
  avr.at(at, [&avr] { avr.uart_send('0', "status\n"); });
  avr.marker(0).ignore_from = at;
  avr.marker(1).ignore_from = at;
  if (query_at != nullptr) *query_at = at;
  return avr.run_until(avr.us_to_cycles(opt.seconds * 1e6));
}

void report_board(Json& report, Avr& avr, const Options& opt, const char* board, uint16_t paint_from) {
  report["board"] = board;
  report["cpu_state"] = avr.state_name();
  report["resets"] = avr.resets();
  // Boot: reset to the first entry into loop() (GPIOR0 bit 0).
  const MarkerStats& loop = avr.marker(0);
  report["boot_ms"] = loop.first_any_rise ? loop.first_any_rise * 1e3 / opt.freq_hz : -1.0;
  report["timing"] = timing_json(avr, opt);
  report["stack"] = stack_json(avr, paint_from);
}

int finish_report(Json& report, Avr& avr, const Checks& checks) {
  report["console_tail"] = tail(avr.uart_text('0'), 1500);
  report["board_status"] = parse_status_line(avr.uart_text('0'));
  report["checks"] = checks.json();
  report["checks_failed"] = checks.failed();
  return checks.failed() ? 1 : 0;
}

Json parse_status_line(const std::string& console) {
  Json out = Json::object();
  size_t pos = std::string::npos;
  for (size_t p = console.find("status "); p != std::string::npos; p = console.find("status ", p + 1)) {
    if (p == 0 || console[p - 1] == '\n' || console[p - 1] == ' ') pos = p;
  }
  if (pos == std::string::npos) return out;
  const size_t eol = console.find('\n', pos);
  std::string line = console.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  std::vector<std::string> w;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && line[i] == ' ') ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ') ++j;
    if (j > i) w.push_back(line.substr(i, j - i));
    i = j;
  }
  out["line"] = line;
  for (size_t k = 1; k + 1 < w.size(); ++k) {
    char* endp = nullptr;
    const double v = strtod(w[k + 1].c_str(), &endp);
    if (endp && *endp == 0 && !w[k + 1].empty() && !isdigit(static_cast<unsigned char>(w[k][0]))) {
      out[w[k]] = v;
      ++k;
    }
  }
  return out;
}

std::string demangle(const std::string& name) {
  int status = 0;
  char* d = abi::__cxa_demangle(name.c_str(), nullptr, nullptr, &status);
  if (status != 0 || !d) return name;
  std::string out(d);
  free(d);
  // Keep it short: drop " [clone ...]" suffixes and the argument list (the parenthesis group that
  // ends the name; "(anonymous namespace)" inside it stays).
  for (size_t c = out.find(" [clone"); c != std::string::npos; c = out.find(" [clone")) out.erase(c);
  while (!out.empty() && out.back() == ' ') out.pop_back();
  if (!out.empty() && out.back() == ')') {
    int depth = 0;
    for (size_t i = out.size(); i-- > 0;) {
      if (out[i] == ')') ++depth;
      if (out[i] == '(' && --depth == 0) {
        out.erase(i);
        break;
      }
    }
  }
  return out;
}

Json timing_json(Avr& avr, const Options& opt) {
  const double us_per_cycle = 1e6 / opt.freq_hz;
  Json t = Json::object();
  auto marker = [&](MarkerStats& m) {
    Json j = Json::object();
    j["pulses"] = m.count;
    j["worst_cycles"] = m.high_max;
    j["worst_us"] = m.high_max * us_per_cycle;
    j["worst_at_ms"] = m.high_max_at * us_per_cycle / 1000.0;
    j["mean_us"] = m.count ? static_cast<double>(m.high_sum) / m.count * us_per_cycle : 0.0;
    j["period_mean_us"] = m.rise_count > 1 ? static_cast<double>(m.period_sum) / (m.rise_count - 1) * us_per_cycle : 0.0;
    j["period_max_us"] = m.period_max * us_per_cycle;
    // The worst pulse depends on what coincides in one run; the spread of the long pulses (a
    // control step, not an idle tick) is what compares two builds of the firmware.
    std::vector<uint32_t> sorted = m.highs;
    std::sort(sorted.begin(), sorted.end());
    Json worst = Json::array();
    for (size_t i = 0; i < 10 && i < sorted.size(); ++i) worst.push(sorted[sorted.size() - 1 - i] * us_per_cycle);
    j["worst10_us"] = worst;
    const uint64_t long_cycles = static_cast<uint64_t>(1000.0 / us_per_cycle);  // 1 ms
    const auto first_long = std::lower_bound(sorted.begin(), sorted.end(), long_cycles);
    const size_t n_long = static_cast<size_t>(sorted.end() - first_long);
    Json lp = Json::object();
    lp["count"] = static_cast<double>(n_long);
    double sum = 0;
    for (auto it = first_long; it != sorted.end(); ++it) sum += *it;
    lp["mean_us"] = n_long ? sum / n_long * us_per_cycle : 0.0;
    lp["p50_us"] = n_long ? first_long[n_long / 2] * us_per_cycle : 0.0;
    lp["p90_us"] = n_long ? first_long[(n_long * 9) / 10] * us_per_cycle : 0.0;
    j["pulses_over_1ms"] = lp;
    return j;
  };
  t["loop"] = marker(avr.marker(0));
  t["step"] = marker(avr.marker(1));
  // Where the time goes: functions of the PC samples (ELF symbols; LTO inlines freely, so a
  // sample lands in the function the code was inlined into).
  const char* names[2] = {"loop", "step"};
  for (int b = 0; b < 2; ++b) {
    Json w = Json::array(), all = Json::array();
    for (const auto& p : avr.profile(b, true, 30)) w.push(fmt("%5.1f%% %s", 100.0 * p.second, demangle(p.first).c_str()));
    for (const auto& p : avr.profile(b, false, 10)) all.push(fmt("%5.1f%% %s", 100.0 * p.second, demangle(p.first).c_str()));
    t[names[b]]["profile_worst"] = w;
    t[names[b]]["profile_all"] = all;
    Json wi = Json::array(), ai = Json::array();
    for (const auto& p : avr.inclusive_profile(b, true, 24)) wi.push(fmt("%5.1f%% %s", 100.0 * p.second, demangle(p.first).c_str()));
    for (const auto& p : avr.inclusive_profile(b, false, 14)) ai.push(fmt("%5.1f%% %s", 100.0 * p.second, demangle(p.first).c_str()));
    t[names[b]]["inclusive_worst"] = wi;
    t[names[b]]["inclusive_all"] = ai;
  }
  t["gpior0_writes"] = avr.gpior0_writes();
  return t;
}

Json stack_json(Avr& avr, uint16_t paint_from) {
  Json s = Json::object();
  const uint16_t first = avr.first_unpainted(paint_from);
  s["heap_start"] = paint_from;
  s["ramend"] = avr.ramend();
  s["deepest_painted_touch"] = first;
  s["sp_min"] = avr.sp_min();
  s["stack_used_max_bytes"] = avr.ramend() - avr.sp_min();
  s["stack_free_min_bytes"] = static_cast<int>(first) - static_cast<int>(paint_from);
  s["stack_free_min_by_sp_bytes"] = static_cast<int>(avr.sp_min()) + 1 - static_cast<int>(paint_from);
  return s;
}

}  // namespace harness
