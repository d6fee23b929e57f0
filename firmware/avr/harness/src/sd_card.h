// SPDX-License-Identifier: MIT
#pragma once
// An SD card in SPI mode on the AVR's SPI (simavr: SPI_IRQ_OUTPUT = byte from the master, the
// card's byte for the same transfer goes back on SPI_IRQ_INPUT; simavr 1.6 sets SPIF only when a
// reply comes, so even "no card" answers 0xFF, as the pulled-up MISO line does).
// Commands: CMD0/8/9/10/12/13/16/17/18/24/25/55/58/59, ACMD13/23/41; SDHC (block addresses) or
// SDSC (byte addresses); programming busy time after each written block; backed by a FAT image.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "avr_sim.h"

namespace harness {

struct SdStats {
  uint64_t commands{0};
  uint64_t blocks_read{0};
  uint64_t blocks_written{0};
  uint64_t illegal{0};
  uint64_t crc_errors{0};  ///< commands or data blocks the card rejected for their CRC
  uint64_t bytes{0};
  bool initialized{false};  ///< ACMD41 reported ready
  uint64_t init_cycle{0};
};

class SdCard {
 public:
  /// present = a card is in the slot; image = its content (a multiple of 512 bytes).
  SdCard(Avr& avr, int cs_pin, bool present, bool sdhc);
  bool load_image(const std::string& path);
  bool save_image(const std::string& path) const;
  /// Busy time after each written block [us]; every slow_every-th block takes slow_us instead.
  double busy_us{800.0};
  uint32_t slow_every{100};
  double slow_us{8000.0};
  const SdStats& stats() const { return _stats; }
  bool present() const { return _present; }

 private:
  uint8_t transfer(uint8_t in);
  void command(uint8_t cmd, uint32_t arg);
  void r1(uint8_t v) { _out.push_back(0xFF); _out.push_back(v); }
  void queue_block(const uint8_t* data, size_t n);
  uint32_t block_of(uint32_t arg) const { return _sdhc ? arg : arg / 512u; }
  bool selected() const;

  Avr& _avr;
  int _cs;
  bool _present;
  bool _sdhc;
  std::vector<uint8_t> _img;
  std::deque<uint8_t> _out;
  uint8_t _cmd[6]{};
  int _cmd_len{0};
  bool _idle{true};
  bool _app{false};
  int _acmd41{0};
  bool _ready{false};
  bool _crc_on{false};
  // Data phase of CMD24/25.
  enum class Rx { kNone, kToken, kData } _rx{Rx::kNone};
  bool _multi_write{false};
  uint32_t _wblock{0};
  std::vector<uint8_t> _wbuf;
  // CMD18
  bool _multi_read{false};
  uint32_t _rblock{0};
  uint64_t _busy_until{0};
  SdStats _stats;
};

}  // namespace harness
