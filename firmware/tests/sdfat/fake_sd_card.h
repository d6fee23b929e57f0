// SPDX-License-Identifier: MIT
#pragma once
// An SD card in SPI mode, emulated byte by byte behind the Spi port interface of sd_card.h, over
// an in-memory image: CMD0/8/16/17/24/55/58/59 and ACMD41, R1/R3/R7 responses, data tokens, data
// response and busy after writes, byte addressing for standard-capacity cards. Stricter than a
// real card where that finds driver bugs: every command's CRC7 is checked (real cards check only
// CMD0/CMD8 unless CRC is on), and commands at full clock before ACMD41 finished are counted.
#include <cstdint>
#include <cstring>
#include <deque>
#include <vector>

#include "sd_protocol.h"

namespace sdtest {

class FakeSdCard {
 public:
  enum class Kind { kSdhc, kSdscV2, kSdscV1, kMmc, kAbsent, kMisoLow };
  struct Options {
    Kind kind{Kind::kSdhc};
    int acmd41_polls{5};        // ACMD41 calls answered "idle" before "ready"
    bool never_ready{false};    // ACMD41 never completes
    int read_latency{3};        // 0xFF bytes before the data token
    bool read_never_ready{false};
    bool read_error_token{false};
    int write_busy{10};         // busy (0x00) bytes after a data response
    bool write_busy_forever{false};
    bool reject_writes{false};  // data response "write error"
    bool corrupt_read_crc{false};
  };

  FakeSdCard(std::vector<uint8_t>* image, Options options) : _image(image), _opt(options) {}

  // --- Spi port --------------------------------------------------------------------------------
  void begin() { ++begins; }
  void set_slow() { _fast = false; }
  void set_fast() { _fast = true; }
  void select() { _cs = true; }
  void deselect() { _cs = false; }
  uint32_t now_ms() { return static_cast<uint32_t>(_bytes / 100u); }  // 100 bytes per "ms"
  void send(const uint8_t* src, uint16_t n) {
    for (uint16_t i = 0; i < n; ++i) transfer(src[i]);
  }
  void receive(uint8_t* dst, uint16_t n) {
    for (uint16_t i = 0; i < n; ++i) dst[i] = transfer(0xFF);
  }
  uint8_t transfer(uint8_t in) {
    ++_bytes;
    if (_opt.kind == Kind::kAbsent) return 0xFF;
    if (_opt.kind == Kind::kMisoLow) return 0x00;
    if (!_cs) {
      if (!_in_spi_mode) ++clocks_before_cmd0;
      return 0xFF;  // a deselected card releases MISO (busy continues internally)
    }
    if (_busy > 0 || _busy_forever) {
      if (_busy > 0) --_busy;
      return 0x00;
    }
    if (!_out.empty()) {
      const uint8_t b = _out.front();
      _out.pop_front();
      if (_out.empty() && _pending_busy) {  // the data response is out: programming starts
        _pending_busy = false;
        _busy = _opt.write_busy;
        _busy_forever = _opt.write_busy_forever;
      }
      return b;
    }
    if (_receiving_block) return receive_block_byte(in);
    if (_frame_len > 0 || (in & 0xC0u) == 0x40u) {
      _frame[_frame_len++] = in;
      if (_frame_len == 6) {
        _frame_len = 0;
        command();
      }
    }
    return 0xFF;
  }

  // --- observations ----------------------------------------------------------------------------
  int begins{0};
  long clocks_before_cmd0{0};  // bytes clocked with CS high before the first CMD0
  int fast_init_commands{0};   // commands sent at full speed before the card was ready
  int crc_errors{0};
  int reads{0};
  int writes{0};
  bool crc_mode{false};
  std::vector<uint8_t> commands;
  /// SPI bytes clocked so far, both ways.
  uint64_t bytes() const { return _bytes; }
  /// Busy bytes still to come from the last write (the card is programming).
  int busy_left() const { return _busy; }

 private:
  void r1(uint8_t v) {
    _out.push_back(0xFF);  // NCR: one byte of delay
    _out.push_back(v);
  }
  uint8_t idle_bit() const { return _idle ? rover::sd::kR1Idle : 0; }
  bool v2() const { return _opt.kind == Kind::kSdhc || _opt.kind == Kind::kSdscV2; }

  void command() {
    const uint8_t cmd = _frame[0] & 0x3Fu;
    const uint32_t arg = (static_cast<uint32_t>(_frame[1]) << 24) | (static_cast<uint32_t>(_frame[2]) << 16) |
                         (static_cast<uint32_t>(_frame[3]) << 8) | _frame[4];
    commands.push_back(cmd);
    if (_idle && _fast && cmd != rover::sd::kCmd17ReadBlock) ++fast_init_commands;
    if ((_frame[5] & 1u) == 0 || (_frame[5] >> 1) != rover::sd::sd_crc7(_frame, 5)) {
      ++crc_errors;
      r1(static_cast<uint8_t>(idle_bit() | rover::sd::kR1CrcError));
      return;
    }
    const bool app = _app;
    _app = false;
    if (cmd == rover::sd::kCmd0GoIdle) {
      _in_spi_mode = true;
      _idle = true;
      _polls = _opt.acmd41_polls;
      _hc_requested = false;
      r1(rover::sd::kR1Idle);
      return;
    }
    if (!_in_spi_mode) return;  // no answer before CMD0
    if (app && cmd == rover::sd::kAcmd41SendOpCond) {
      if (_opt.kind == Kind::kMmc) {
        r1(static_cast<uint8_t>(idle_bit() | rover::sd::kR1IllegalCommand));
        return;
      }
      _hc_requested = (arg & rover::sd::kAcmd41Hcs) != 0;
      if (!_opt.never_ready && --_polls <= 0) _idle = false;
      r1(idle_bit());
      return;
    }
    switch (cmd) {
      case rover::sd::kCmd8SendIfCond:
        if (!v2()) {
          r1(static_cast<uint8_t>(idle_bit() | rover::sd::kR1IllegalCommand));
          return;
        }
        r1(idle_bit());
        _out.insert(_out.end(), {0x00, 0x00, static_cast<uint8_t>((arg >> 8) & 0x0Fu), static_cast<uint8_t>(arg)});
        return;
      case rover::sd::kCmd55AppCmd:
        if (_opt.kind == Kind::kMmc) {
          r1(static_cast<uint8_t>(idle_bit() | rover::sd::kR1IllegalCommand));
          return;
        }
        _app = true;
        r1(idle_bit());
        return;
      case rover::sd::kCmd58ReadOcr: {
        r1(idle_bit());
        // CCS is valid once ready; an SDHC card reports it only if the host asked (HCS).
        const bool ccs = !_idle && _opt.kind == Kind::kSdhc && _hc_requested;
        const uint32_t ocr = 0x00FF8000u | (_idle ? 0u : 0x80000000u) | (ccs ? 0x40000000u : 0u);
        _out.insert(_out.end(), {static_cast<uint8_t>(ocr >> 24), static_cast<uint8_t>(ocr >> 16),
                                 static_cast<uint8_t>(ocr >> 8), static_cast<uint8_t>(ocr)});
        return;
      }
      case rover::sd::kCmd59CrcOnOff:
        crc_mode = (arg & 1u) != 0;
        r1(idle_bit());
        return;
      case rover::sd::kCmd16SetBlockLen:
        r1(static_cast<uint8_t>(idle_bit() | (arg == 512 ? 0u : 0x40u)));
        return;
      case rover::sd::kCmd17ReadBlock:
      case rover::sd::kCmd24WriteBlock: {
        uint32_t lba = 0;
        if (_idle || !block_of(arg, &lba)) {
          r1(static_cast<uint8_t>(idle_bit() | (_idle ? rover::sd::kR1IllegalCommand : 0x20u)));  // address error
          return;
        }
        r1(0x00);
        if (cmd == rover::sd::kCmd17ReadBlock) {
          ++reads;
          if (_opt.read_never_ready) return;
          for (int i = 0; i < _opt.read_latency; ++i) _out.push_back(0xFF);
          if (_opt.read_error_token) {
            _out.push_back(0x08);  // error token: out of range
            return;
          }
          _out.push_back(rover::sd::kDataStartToken);
          const uint8_t* p = _image->data() + static_cast<size_t>(lba) * 512u;
          _out.insert(_out.end(), p, p + 512);
          uint16_t crc = rover::sd::sd_crc16(p, 512);
          if (_opt.corrupt_read_crc) crc ^= 1u;
          _out.push_back(static_cast<uint8_t>(crc >> 8));
          _out.push_back(static_cast<uint8_t>(crc));
        } else {
          _receiving_block = true;
          _block_lba = lba;
          _block_pos = -1;
        }
        return;
      }
      default:
        r1(static_cast<uint8_t>(idle_bit() | rover::sd::kR1IllegalCommand));
    }
  }

  bool block_of(uint32_t arg, uint32_t* lba) const {
    const bool hc = _opt.kind == Kind::kSdhc && _hc_requested;
    if (!hc && (arg % 512u) != 0) return false;
    *lba = hc ? arg : arg / 512u;
    return static_cast<size_t>(*lba) * 512u + 512u <= _image->size();
  }

  uint8_t receive_block_byte(uint8_t in) {
    if (_block_pos < 0) {  // waiting for the start token
      if (in == rover::sd::kDataStartToken) _block_pos = 0;
      return 0xFF;
    }
    if (_block_pos < 514) {
      _block[static_cast<size_t>(_block_pos++)] = in;
      if (_block_pos < 514) return 0xFF;
      _receiving_block = false;
      const uint16_t crc = static_cast<uint16_t>((_block[512] << 8) | _block[513]);
      uint8_t response = 0xE0u | rover::sd::kDataAccepted;
      if (crc_mode && crc != rover::sd::sd_crc16(_block, 512)) {
        response = 0xE0u | rover::sd::kDataCrcError;
      } else if (_opt.reject_writes) {
        response = 0xE0u | rover::sd::kDataWriteError;
      } else {
        std::memcpy(_image->data() + static_cast<size_t>(_block_lba) * 512u, _block, 512);
        ++writes;
      }
      _pending_busy = true;
      _out.push_back(response);
      return 0xFF;
    }
    return 0xFF;
  }


  std::vector<uint8_t>* _image;
  Options _opt;
  bool _cs{false};
  bool _fast{false};
  bool _in_spi_mode{false};
  bool _idle{true};
  bool _app{false};
  bool _hc_requested{false};
  int _polls{0};
  uint64_t _bytes{0};
  uint8_t _frame[6]{};
  int _frame_len{0};
  std::deque<uint8_t> _out;
  bool _receiving_block{false};
  uint32_t _block_lba{0};
  int _block_pos{-1};
  uint8_t _block[514]{};
  bool _pending_busy{false};
  int _busy{0};
  bool _busy_forever{false};
};

}  // namespace sdtest
