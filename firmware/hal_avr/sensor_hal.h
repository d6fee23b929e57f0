// SPDX-License-Identifier: MIT
#pragma once
// Everything the sensor board sketch touches, behind three calls (read the HAL, tick, write the
// HAL): the I2C bus with the MPU6050, the compass and the LCD, the encoders, the sonars, the IR
// pins, the GPS UART (Serial1, bytes handed to the core's NMEA parser unchanged), the link to the
// motor board, the console, the CSV log stream and the SD card logger (hal_avr/sd, when built in).
#include <stdint.h>

#include "hal_avr/board_link.h"
#include "hal_avr/console.h"
#include "hal_avr/hal_settings.h"
#include "hal_avr/lcd_pcf8574.h"
#include "hal_avr/magnetometer.h"
#include "hal_avr/mpu6050.h"
#include "rover/app/sensor_board.h"

namespace rover {
namespace hal {

class SensorHal {
 public:
  /// setup(): console, EEPROM configuration, I2C drivers (compass detection waits up to 300 ms, so
  /// that the board is built with the detected chip's gain), the board itself (a static object),
  /// pins and interrupts, link, SD card, log header, watchdog. Returns the board to tick.
  app::SensorBoard* begin();
  /// Readings since the last call into *in (in->clear() after the tick).
  void read(uint32_t now_us, app::SensorInputs* in);
  /// Act on the tick's outputs: fire a sonar, send frames, log, LCD, console.
  void write(uint32_t now_us, const app::SensorOutputs& out);
  /// One "# status ..." report on the console.
  void print_status() const;

 private:
  void update_lcd(uint32_t now_us, const app::SensorOutputs& out);
  void start_io();
  /// One SD block transfer, if the card is free, rows are waiting and the pass has time left.
  void sd_service(uint32_t now_us);
  void sd_result(uint8_t status);

  app::SensorBoard* _board{nullptr};
  HalSettings _settings{};
  Mpu6050 _gyro;
  Magnetometer _mag;
  LcdPcf8574 _lcd;
  SensorLink _link;
  Console _console;
  uint8_t _gps[32]{};
  uint32_t _gps_bytes{0};
  uint32_t _next_lcd_us{0};
  uint32_t _last_status_us{0};
  bool _have_status{false};
  uint32_t _status_read_due_us{0};  // link::kStatusReadDelayUs after the last sensor frame
  bool _status_read_due{false};
  uint8_t _gps_frame[link::kGpsFrameSize]{};  // a GPS frame held until then
  uint8_t _gps_frame_size{0};
  bool _sd_ok{false};
  uint8_t _sd_status{0};  // last sd::FatStatus other than kOk
  uint32_t _loops{0};
};

}  // namespace hal
}  // namespace rover
