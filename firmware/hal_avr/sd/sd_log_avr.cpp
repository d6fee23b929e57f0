// SPDX-License-Identifier: MIT
// AVR only (the host test build skips *_avr.cpp).
#include "sd_log.h"

#include "rover/log/log_record.h"

namespace rover {
namespace sd {
namespace {

AvrSdCard::Params default_card_params() {
  AvrSdCard::Params p;
  p.defer_write_busy = true;
  return p;
}

}  // namespace

SdLog::SdLog() : _spi(), _card(_spi, default_card_params()), _fat(_card.block_device()) {}

SdLog::SdLog(const FatLogger::Params& params, const AvrSdCard::Params& card_params, uint8_t spi_fast_divider)
    : _spi(spi_fast_divider), _card(_spi, card_params), _fat(_card.block_device(), params) {}

FatStatus SdLog::begin(bool write_header) {
  if (!_card.begin()) return FatStatus::kIoError;
  FatStatus s = _fat.mount();
  if (s == FatStatus::kOk) s = _fat.open_next_log();
  if (s != FatStatus::kOk || !write_header) return s;
  char header[log::kHeaderChars + 1];
  const size_t n = log::format_header(header, sizeof header);
  // Through the queue, waiting here (the header lives on this stack frame): the sketch then needs
  // no blocking append() and the linker drops it (~1 KB of flash).
  s = _fat.queue(header, static_cast<uint16_t>(n));
  if (s == FatStatus::kOk) s = _fat.flush();
  return s;
}

FatStatus SdLog::append(const char* data, uint16_t len) {
  if (!_fat.file_open()) return off_status();
  return _fat.append(data, len);
}

}  // namespace sd
}  // namespace rover
