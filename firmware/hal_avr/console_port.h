// SPDX-License-Identifier: MIT
#pragma once
// USART0 (the USB serial port: console and CSV log) as an Arduino Print, with the buffers sized
// for this job instead of HardwareSerial's 64 + 64 bytes, eight register pointers and vtable
// (157 bytes + 18): a 32-byte receive ring (typed or pasted command lines; the loop reads it every
// pass) and a 64-byte send ring (the log stream refills it from the loop). print() of numbers,
// F() strings and floats comes from Print. write() waits while the ring is full, so only short
// console lines should use it directly; log rows go through serial_log_offer() (console.h).
#include <Print.h>
#include <stdint.h>

namespace rover {
namespace hal {

class ConsolePort : public Print {
 public:
  /// 8N1 at baud (double speed: 115200 is 117647 on 16 MHz, like HardwareSerial).
  void begin(uint32_t baud);
  /// Received bytes waiting.
  int available() const;
  /// Next received byte, or -1.
  int read();
  /// Bytes write() can take without waiting.
  int availableForWrite() override;
  size_t write(uint8_t b) override;
  using Print::write;
  /// Wait until every queued byte has left the UART.
  void flush() override;
  /// Received bytes lost because the ring was full.
  uint16_t lost() const;
};

/// The board's console port.
extern ConsolePort console_port;

}  // namespace hal
}  // namespace rover
