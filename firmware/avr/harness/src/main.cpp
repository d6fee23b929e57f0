// SPDX-License-Identifier: MIT
// megarover-avr-harness: run one board's .elf in simavr with its peripherals emulated, for N
// simulated seconds, and report timing, stack, frames and the checks against the host core.
//   megarover-avr-harness --board sensor|motor --elf FILE [--pins-header H] [--seconds N] [--json]
// Exit code: 0 all checks passed, 1 a check failed, 2 bad usage / cannot load.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "common.h"

extern "C" {
#include <simavr/sim_avr.h>
}

using namespace harness;

namespace {

void usage() {
  fprintf(stderr,
          "usage: megarover-avr-harness --board sensor|motor --elf FILE [options]\n"
          "  --pins-header FILE   C/C++ header with the board's pin constants (firmware/hal_avr/board_pins.h)\n"
          "  --pin ROLE=VALUE     override one role (pin number, D22/A3, or a constant name)\n"
          "  --seconds N          simulated seconds (default 5)\n"
          "  --json               the report is JSON on stdout (always; accepted for scripts)\n"
          "  --compass hmc|qmc|none, --no-gyro        which sensors are on the bus (sensor board)\n"
          "  --sd none|sdhc|sdsc, --sd-image FILE, --sd-out FILE, --sd-busy-us US, --sd-slow EVERY:US\n"
          "  --link auto|i2c|uart  board link transport (motor board: i2c unless uart)\n"
          "  --command LINE       serial command sent to the board at boot (repeatable; also applied to the\n"
          "                       host MotorBoard the motor board is compared with)\n"
          "  --wheel-speed L,R    sensor board: tread speeds after the still phase [m/s] (default 0.30,0.24)\n"
          "  --still S            sensor board: seconds standing still at boot (default 1.5)\n"
          "  --warmup S           ignore loop/tick timing before S seconds (default 0.5)\n"
          "  --bus-hz HZ          I2C clock the harness master uses (default 100000)\n"
          "  --lcd-addr 0xNN      PCF8574 LCD address (default 0x27)\n"
          "  --freq HZ            CPU clock (default 16000000)\n"
          "  --lockstep           motor board: send each frame only once the board has handled the last one\n"
          "  --obstacles X,Y,R;.. motor board: obstacle circles [m] instead of the default two\n"
          "                       (frame clock 20 ms per frame), for an exact comparison with the host board\n"
          "  --selftest           the harness's own test firmware (firmware/avr/harness/testfw)\n");
}

bool need(int i, int argc, const char* opt) {
  if (i + 1 >= argc) {
    fprintf(stderr, "megarover-avr-harness: %s needs a value\n", opt);
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&](std::string* out) {
      if (!need(i, argc, a.c_str())) return false;
      *out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--board") {
      if (!val(&opt.board)) return 2;
    } else if (a == "--elf") {
      if (!val(&opt.elf)) return 2;
    } else if (a == "--pins-header") {
      if (!val(&opt.pins_header)) return 2;
      if (!opt.pins.load_header(opt.pins_header)) {
        fprintf(stderr, "megarover-avr-harness: cannot read %s\n", opt.pins_header.c_str());
        return 2;
      }
    } else if (a == "--pin") {
      std::string err;
      if (!val(&v) || !opt.pins.set(v, &err)) {
        fprintf(stderr, "megarover-avr-harness: --pin: %s\n", err.c_str());
        return 2;
      }
    } else if (a == "--seconds") {
      if (!val(&v)) return 2;
      opt.seconds = atof(v.c_str());
    } else if (a == "--json") {
      // The report is JSON anyway.
    } else if (a == "--lockstep") {
      opt.lockstep = true;
    } else if (a == "--obstacles") {
      if (!val(&v)) return 2;
      opt.obstacles = v;
    } else if (a == "--selftest") {
      opt.selftest = true;
    } else if (a == "--compass") {
      if (!val(&opt.compass)) return 2;
    } else if (a == "--no-gyro") {
      opt.gyro = false;
    } else if (a == "--sd") {
      if (!val(&opt.sd)) return 2;
    } else if (a == "--sd-image") {
      if (!val(&opt.sd_image)) return 2;
    } else if (a == "--sd-out") {
      if (!val(&opt.sd_out)) return 2;
    } else if (a == "--sd-busy-us") {
      if (!val(&v)) return 2;
      opt.sd_busy_us = atof(v.c_str());
    } else if (a == "--sd-slow") {
      if (!val(&v)) return 2;
      if (sscanf(v.c_str(), "%u:%lf", &opt.sd_slow_every, &opt.sd_slow_us) != 2) {
        fprintf(stderr, "megarover-avr-harness: --sd-slow EVERY:US\n");
        return 2;
      }
    } else if (a == "--link") {
      if (!val(&opt.link)) return 2;
    } else if (a == "--command") {
      if (!val(&v)) return 2;
      opt.commands.push_back(v);
    } else if (a == "--wheel-speed") {
      if (!val(&v)) return 2;
      if (sscanf(v.c_str(), "%lf,%lf", &opt.v_left_m_s, &opt.v_right_m_s) != 2) {
        fprintf(stderr, "megarover-avr-harness: --wheel-speed L,R\n");
        return 2;
      }
    } else if (a == "--still") {
      if (!val(&v)) return 2;
      opt.still_s = atof(v.c_str());
    } else if (a == "--warmup") {
      if (!val(&v)) return 2;
      opt.warmup_s = atof(v.c_str());
    } else if (a == "--bus-hz") {
      if (!val(&v)) return 2;
      opt.bus_hz = static_cast<uint32_t>(atol(v.c_str()));
    } else if (a == "--lcd-addr") {
      if (!val(&v)) return 2;
      opt.lcd_addr = static_cast<uint8_t>(strtol(v.c_str(), nullptr, 0));
    } else if (a == "--freq") {
      if (!val(&v)) return 2;
      opt.freq_hz = static_cast<uint32_t>(atol(v.c_str()));
    } else if (a == "--trace-frames") {
      if (!val(&opt.trace_frames)) return 2;
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      fprintf(stderr, "megarover-avr-harness: unknown option %s\n", a.c_str());
      usage();
      return 2;
    }
  }
  if ((opt.board != "sensor" && opt.board != "motor") || opt.elf.empty() || opt.seconds <= 0) {
    usage();
    return 2;
  }
  // simavr prints "Loaded N .text" and similar; keep stdout for the report.
  avr_global_logger_set([](avr_t*, const int level, const char* format, va_list ap) {
    if (level <= LOG_ERROR) vfprintf(stderr, format, ap);
  });

  Json report = Json::object();
  report["elf"] = opt.elf;
  report["seconds"] = opt.seconds;
  report["f_cpu_hz"] = opt.freq_hz;
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = opt.board == "sensor" ? run_sensor_board(opt, report) : run_motor_board(opt, report);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rc == 2) return 2;
  report["wall_s"] = wall;
  report["sim_speed_x_realtime"] = wall > 0 ? opt.seconds / wall : 0.0;
  Json pins = Json::object();
  for (const auto& role : opt.pins.roles_used()) {
    pins[role] = fmt("%d (%s)", opt.pins.get(role, -1), opt.pins.source(role).c_str());
  }
  report["pins"] = pins;
  // The report is always JSON (indented, readable as it is); --json only says so explicitly.
  printf("%s\n", report.dump(2).c_str());
  return rc;
}
