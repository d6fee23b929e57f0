// SPDX-License-Identifier: MIT
#include "hal_avr/sensor_hal.h"

#include <Arduino.h>
#include <avr/io.h>
#include <avr/pgmspace.h>

#include <new>
#include <string.h>

#include "hal_avr/board_pins.h"
#include "hal_avr/boot_config.h"
#include "hal_avr/console_port.h"
#include "hal_avr/encoders.h"
#include "hal_avr/progmem.h"
#include "hal_avr/rover_config.h"
#include "hal_avr/sonars.h"
#include "hal_avr/system.h"
#include "hal_avr/twi.h"
#include "hal_avr/uart.h"
#include "rover/app/board_clock.h"
#include "rover/log/log_record.h"

// The SD card logger is the "sdfat" part of hal_avr (hal_avr/sd/sd_log.h). Build without it with
// EXTRA_DEFS=-DROVER_ENABLE_SD=0 (the CSV rows still go to the serial port).
#ifndef ROVER_ENABLE_SD
#if defined(__has_include)
#if __has_include("hal_avr/sd/sd_log.h")
#define ROVER_ENABLE_SD 1
#endif
#endif
#endif
#ifndef ROVER_ENABLE_SD
#define ROVER_ENABLE_SD 0
#endif
#if ROVER_ENABLE_SD
#include "hal_avr/sd/sd_log.h"
#endif

namespace rover {
namespace hal {

namespace {
union BoardStorage {
  BoardStorage() {}
  app::SensorBoard board;
} g_board_storage;

#if ROVER_ENABLE_SD
sd::SdLog g_sd;
#endif

// How long setup waits for the compass detection (it sets the gain the board is built with) [us].
constexpr uint32_t kDetectWaitUs = 300000;

#if ROVER_ENABLE_SD
// The SD card gets a loop pass's one block transfer (~0.7 ms at 8 MHz, plus the card's read
// latency) only if the pass has used less than this so far [us]: a pass that formatted a log row
// (3-6 ms of tick) or the LCD text leaves it to the next one, so no pass goes past ~5 ms for it.
constexpr uint32_t kSdPollLatestUs = 2500;
#endif

Mpu6050Params gyro_params(const sensing::GyroParams& g) {
  Mpu6050Params p;
  p.range = g.range;
  p.period_us = config::kGyroPeriodUs;
  return p;
}

MagnetometerParams mag_params(int16_t overflow_raw) {
  MagnetometerParams p;
  p.period_us = config::kCompassPeriodUs;
  p.overflow_raw = overflow_raw;
  return p;
}

}  // namespace

app::SensorBoard* SensorHal::begin() {
  console_begin();
  FlashDefault<app::BoardConfig> config;
  const BootStatus boot = load_boot_config(&config.get());
  bool stored = false;
  _settings = load_hal_settings(&stored);
  console_print_boot(F("sensor_board"), boot, stored);
  console_print_config(config.get(), _settings);

  FlashDefault<app::SensorBoardParams> params;
  twi_begin(config::kI2cClockHz);
  _gyro = Mpu6050(gyro_params(params.get().gyro));
  _mag = Magnetometer(mag_params(params.get().compass.overflow_raw));
  const uint32_t t0 = micros();
  _gyro.begin(t0);
  _mag.begin(t0);
  _lcd.begin(t0);
  int16_t dummy = 0;
  while (!_mag.detected_once() && micros() - t0 < kDetectWaitUs) {
    const uint32_t now = micros();
    twi_poll(now);
    _gyro.service(now, &dummy);
    _mag.service(now, &dummy, &dummy, &dummy);
  }
  if (_mag.chip() != MagChip::kNone) params.get().compass.lsb_per_ut = mag_lsb_per_ut(_mag.chip());
  console_line();
  console_port.print(F("compass "));
  console_port.print(flash_text(mag_chip_name_flash(_mag.chip())));
  console_port.print(F(" gyro "));
  console_port.println(_gyro.address() != 0 ? F("found") : F("not yet"));

  // Built once, here, with the configuration and the compass gain just found, in static storage
  // (placement new: a function-local static would add an 8-byte guard).
  _board = new (&g_board_storage.board) app::SensorBoard(config.get(), params.get());
  start_io();
  return _board;
}

void SensorHal::start_io() {
  encoders_begin();
  sonars_begin();
  pinMode(pins::kIrLeft, INPUT_PULLUP);
  pinMode(pins::kIrMiddle, INPUT_PULLUP);
  pinMode(pins::kIrRight, INPUT_PULLUP);
  gps_uart_begin(config::kGpsBaud);
  _link.begin(_settings.link);

  console_line();
  console_port.print(F("link "));
  console_port.print(flash_text(link_transport_name_flash(_settings.link)));
#if ROVER_ENABLE_SD
  // The new LOGnnnnn.CSV starts with the header line (SdLog::begin writes it).
  const sd::FatStatus st = g_sd.begin();
  _sd_status = static_cast<uint8_t>(st);
  _sd_ok = st == sd::FatStatus::kOk;
  console_port.print(F(" sd "));
  if (_sd_ok) {
    console_port.print(F("LOG"));
    console_port.println(g_sd.log_number());
  } else {
    console_port.print(F("off fat_status "));
    console_port.print(_sd_status);
    console_port.print(F(" card_error "));
    console_port.println(static_cast<uint8_t>(g_sd.card().error()));
  }
#else
  console_port.println(F(" sd not built"));
#endif
  // The serial stream starts with the same header line.
  char header[log::kHeaderChars + 1];
  const size_t n = log::format_header(header, sizeof header);
  console_port.write(reinterpret_cast<const uint8_t*>(header), n);
  console_port.flush();
  watchdog_enable(config::kSensorWatchdogMs);
  _next_lcd_us = micros();
}

void SensorHal::read(uint32_t now_us, app::SensorInputs* in) {
  watchdog_feed();
  ++_loops;
  twi_poll(now_us);
  if (_gyro.service(now_us, &in->gyro_z_raw)) in->gyro_fresh = true;
  if (_mag.service(now_us, &in->mag_x_raw, &in->mag_y_raw, &in->mag_z_raw)) in->compass_fresh = true;
  sonars_service(now_us, in);
  encoders_drain(now_us, in);
  // IR modules: PC7, PC5, PC3 (one port read).
  const uint8_t pc = PINC;
  in->ir_left_high = (pc & _BV(PC7)) != 0;
  in->ir_middle_high = (pc & _BV(PC5)) != 0;
  in->ir_right_high = (pc & _BV(PC3)) != 0;
  const uint8_t n = gps_uart_read(_gps, sizeof _gps);
  if (n > 0) {
    in->gps_bytes = _gps;
    in->gps_size = n;
    _gps_bytes += n;
  }
  _link.service(now_us, in);
  if (in->status_size > 0) {
    _have_status = true;
    _last_status_us = now_us;
  }
  if (_board == nullptr) return;
  if (!_console.poll()) return;
  app::BoardConfig c = _board->config();
  const ConsoleEvent ev = _console.handle(&c, &_settings);
  if (ev == ConsoleEvent::kConfigChanged) {
    _board->configure(c);
    console_config_applied(c, _settings);
  }
  if (ev == ConsoleEvent::kStatus) print_status();
}

void SensorHal::write(uint32_t now_us, const app::SensorOutputs& out) {
  if (out.fire_sonar) sonars_fire(out.sonar_to_fire, now_us);
  if (out.sensor_frame_fresh) _link.send(out.sensor_frame, out.sensor_frame_size);
  // Everything else in the second half of the frame period, when the motor board is done with
  // the frame (link::kStatusReadDelayUs): a GPS frame from the first half waits for it.
  if (out.sensor_frame_fresh) {
    _status_read_due = true;
    _status_read_due_us = now_us + link::kStatusReadDelayUs;
  }
  if (out.gps_frame_fresh && out.gps_frame_size <= sizeof _gps_frame) {
    memcpy(_gps_frame, out.gps_frame, out.gps_frame_size);
    _gps_frame_size = out.gps_frame_size;
  }
  const bool second_half = !_status_read_due || app::time_reached(now_us, _status_read_due_us);
  if (_gps_frame_size > 0 && second_half) {
    _link.send(_gps_frame, _gps_frame_size);
    _gps_frame_size = 0;
  }
  if (_status_read_due && second_half) {
    _status_read_due = false;
    _link.request_status();
  }
  if (out.log_fresh) {
    serial_log_offer(out.log_line, out.log_size);
#if ROVER_ENABLE_SD
    // No SPI here: the row is copied into the SD block buffer or, if that is busy, read from
    // log_line later (which stays as it is until the next row). sd_service() writes it.
    if (_sd_ok) sd_result(static_cast<uint8_t>(g_sd.queue(out.log_line, out.log_size)));
#endif
  }
  serial_log_service();
  update_lcd(now_us, out);
  sd_service(now_us);
}

void SensorHal::sd_service(uint32_t now_us) {
#if ROVER_ENABLE_SD
  if (!_sd_ok || micros() - now_us > kSdPollLatestUs) return;
  sd_result(static_cast<uint8_t>(g_sd.poll()));  // nothing to do: returns at once, no SPI
#else
  (void)now_us;
#endif
}

void SensorHal::sd_result(uint8_t status) {
#if ROVER_ENABLE_SD
  // kDiskFull / kFileFull only cost rows (counted); an I/O error turns the log off.
  if (status != static_cast<uint8_t>(sd::FatStatus::kOk)) _sd_status = status;
  _sd_ok = g_sd.ready();
#else
  (void)status;
#endif
}

void SensorHal::update_lcd(uint32_t now_us, const app::SensorOutputs& out) {
  // Formatting the two lines costs ~0.9 ms: not in a pass that also formatted a log row.
  if (!out.log_fresh && app::time_reached(now_us, _next_lcd_us)) {
    _next_lcd_us = app::next_deadline(now_us, _next_lcd_us, config::kLcdPeriodUs);
    char l1[app::kLcdColumns + 1];
    char l2[app::kLcdColumns + 1];
    const uint8_t line_code = _board != nullptr ? _board->line().state().code() : 0;
    if (_have_status && now_us - _last_status_us <= config::kLcdLinkLostUs) {
      app::format_lcd(out.status, line_code, l1, l2);
      _lcd.set_text(l1, l2);
    } else {
      strcpy_P(l1, PSTR("NO MOTOR LINK"));
      strcpy_P(l2, PSTR("link "));
      strcat_P(l2, link_transport_name_flash(_link.transport()));
      _lcd.set_text(l1, l2);
    }
  }
  _lcd.service(now_us);
}

void SensorHal::print_status() const {
  console_line();
  console_port.print(F("status sensor_board"));
  console_print_counter(F("loops "), _loops);
  console_print_counter(F("stack_free_min "), stack_free_min_bytes());
  console_print_counter(F("gyro_state "), static_cast<uint8_t>(_gyro.state()));
  console_print_counter(F("gyro_samples "), _gyro.counters().samples);
  console_print_counter(F("gyro_errors "), _gyro.counters().read_errors);
  console_print_counter(F("gyro_reinits "), _gyro.counters().reinits);
  console_print_counter(F("gyro_freezes "), _gyro.counters().freezes);
  console_port.print(F(" compass "));
  console_port.print(flash_text(mag_chip_name_flash(_mag.chip())));
  console_print_counter(F("compass_samples "), _mag.counters().samples);
  console_print_counter(F("lcd_addr "), _lcd.address());
  console_print_counter(F("lcd_failures "), _lcd.failures());
  const TwiCounters t = twi_counters();
  console_print_counter(F("twi_ok "), t.transfers_ok);
  console_print_counter(F("twi_nack "), static_cast<uint32_t>(t.address_nacks) + t.data_nacks);
  console_print_counter(F("twi_timeouts "), t.timeouts);
  console_print_counter(F("twi_bus_errors "), t.bus_errors);
  console_print_counter(F("twi_recoveries "), twi_recoveries());
  console_print_counter(F("link_sent "), _link.counters().frames_sent);
  console_print_counter(F("link_send_errors "), _link.counters().send_errors);
  console_print_counter(F("link_dropped "), _link.counters().send_dropped);
  console_print_counter(F("status_read "), _link.counters().frames_received);
  console_print_counter(F("status_errors "), _link.counters().receive_errors);
  console_print_counter(F("enc_dropped "), static_cast<uint32_t>(encoder_dropped_left()) + encoder_dropped_right());
  console_print_counter(F("sonar_meas "), sonars_measurements());
  console_print_counter(F("sonar_no_pulse "), sonars_no_pulse());
  console_print_counter(F("gps_bytes "), _gps_bytes);
  console_print_counter(F("gps_lost "), gps_uart_lost());
  console_print_counter(F("log_dropped "), serial_log_dropped());
  console_print_counter(F("sd "), _sd_ok ? 1u : 0u);
  console_print_counter(F("sd_status "), _sd_status);
#if ROVER_ENABLE_SD
  console_print_counter(F("sd_rows "), g_sd.rows_written());  // the header line included
  console_print_counter(F("sd_dropped "), g_sd.rows_dropped());
  console_print_counter(F("sd_card_error "), static_cast<uint8_t>(g_sd.card().error()));
#endif
  console_port.println();
}

}  // namespace hal
}  // namespace rover
