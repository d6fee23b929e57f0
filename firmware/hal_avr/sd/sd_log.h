// SPDX-License-Identifier: MIT
#pragma once
// The sensor board's SD log in one object: the card on the Mega's hardware SPI (CS D53) and the
// FAT logger over it. A sketch keeps one static SdLog, calls begin() once in setup() (blocking,
// up to ~2 s with a slow card; a few ms without a card), then queue() once per log row
// (SensorOutputs::log_line / log_size) and poll() once per loop pass: neither waits for the card,
// poll() moves at most one 512-byte block (~0.7 ms at 8 MHz). append() is the blocking
// alternative. RAM: ~680 bytes static (512 of them the block buffer, which is also the queue).
#include <stdint.h>

#include "avr_spi.h"
#include "fat_logger.h"
#include "sd_card.h"

namespace rover {
namespace sd {

/// Card type used on the AVR.
using AvrSdCard = SdCard<AvrSpi>;

class SdLog {
 public:
  /// Defaults: FatLogger::Params{} (a record is committed by every append), SD clock 8 MHz, and
  /// deferred write busy (the card programs the last block while the loop goes on; see sd_card.h).
  SdLog();
  SdLog(const FatLogger::Params& params, const AvrSdCard::Params& card_params, uint8_t spi_fast_divider);

  /// Initialise the card, mount, repair the last log after a power cut, open the next LOGnnnnn.CSV
  /// and (write_header) append the CSV header line (rover::log::format_header, 474 bytes; needs
  /// ~0.6 KB of stack once). kIoError with card().error() != kNone: the card itself failed (none
  /// inserted, ...). May be called again (e.g. after an error; it then starts a new file).
  FatStatus begin(bool write_header = true);
  /// Append one record (<= kMaxAppendBytes, e.g. SensorOutputs::log_line / log_size), blocking
  /// until it is committed (4+ block transfers and the card's busy time). After an error the log
  /// stays off (every call returns the error) until begin() succeeds again.
  FatStatus append(const char* data, uint16_t len);
  /// Queue one record without any SPI (FatLogger::queue): data must stay unchanged until the next
  /// queue() (log_line does: the board rewrites it only with the next row). Same errors as append().
  FatStatus queue(const char* data, uint16_t len) { return ready() ? _fat.queue(data, len) : off_status(); }
  /// At most one block transfer of the queued rows, none while the card is busy (2 SPI bytes to
  /// look) or with nothing queued (no SPI). kIoError: the log is off; kDiskFull: a row was dropped.
  FatStatus poll() { return ready() ? _fat.poll() : off_status(); }
  /// Nothing queued or unwritten.
  bool idle() const { return _fat.idle(); }
  /// Rows of the open file committed so far (append, header included, or queue).
  uint32_t rows_written() const { return _fat.records_written(); }
  /// Rows queue() took that will never reach the card (the card was too slow, full, or failed).
  uint32_t rows_dropped() const { return _fat.records_dropped(); }
  /// True while a log file is open.
  bool ready() const { return _fat.file_open(); }
  /// Number of the open file (LOGnnnnn), 0 if none.
  uint32_t log_number() const { return _fat.log_number(); }
  /// Bytes written to the open file.
  uint32_t file_size() const { return _fat.file_size(); }
  /// The parts, for diagnostics (card type, error codes, FAT type).
  AvrSdCard& card() { return _card; }
  FatLogger& fat() { return _fat; }

 private:
  FatStatus off_status() const {
    const FatStatus last = _fat.last_status();
    return last == FatStatus::kOk ? FatStatus::kNoFile : last;
  }

  AvrSpi _spi;
  AvrSdCard _card;
  FatLogger _fat;
};

}  // namespace sd
}  // namespace rover
