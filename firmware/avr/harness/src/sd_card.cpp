// SPDX-License-Identifier: MIT
#include "sd_card.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

extern "C" {
#include <simavr/avr_spi.h>
}

namespace harness {
namespace {

// CRC16-CCITT (XMODEM: poly 0x1021, init 0) of SD data blocks, and CRC7 (poly 0x09) of commands.
uint16_t crc16(const uint8_t* p, size_t n) {
  uint16_t c = 0;
  for (size_t i = 0; i < n; ++i) {
    c = static_cast<uint16_t>(c ^ (p[i] << 8));
    for (int b = 0; b < 8; ++b) c = static_cast<uint16_t>((c & 0x8000) ? (c << 1) ^ 0x1021 : c << 1);
  }
  return c;
}
uint8_t crc7(const uint8_t* p, size_t n) {
  uint8_t c = 0;
  for (size_t i = 0; i < n; ++i) {
    uint8_t d = p[i];
    for (int b = 0; b < 8; ++b) {
      c = static_cast<uint8_t>(c << 1);
      if ((d ^ c) & 0x80) c ^= 0x09;
      d = static_cast<uint8_t>(d << 1);
    }
  }
  return static_cast<uint8_t>(c & 0x7F);
}

}  // namespace

SdCard::SdCard(Avr& avr, int cs, bool present, bool sdhc) : _avr(avr), _cs(cs), _present(present), _sdhc(sdhc) {
  avr_irq_t* out = avr_io_getirq(avr.raw(), AVR_IOCTL_SPI_GETIRQ(0), SPI_IRQ_OUTPUT);
  avr_irq_register_notify(
      out,
      [](avr_irq_t*, uint32_t value, void* param) {
        auto* self = static_cast<SdCard*>(param);
        const uint8_t reply = self->transfer(static_cast<uint8_t>(value));
        avr_raise_irq(avr_io_getirq(self->_avr.raw(), AVR_IOCTL_SPI_GETIRQ(0), SPI_IRQ_INPUT), reply);
      },
      this);
  // A deselect ends whatever command was half sent.
  _avr.on_pin_change(_cs, [this](bool high) {
    if (high) {
      _cmd_len = 0;
      _out.clear();
    }
  });
}

bool SdCard::load_image(const std::string& path) {
  FILE* f = fopen(path.c_str(), "rb");
  if (!f) return false;
  fseek(f, 0, SEEK_END);
  const long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  if (n <= 0 || n % 512 != 0) {
    fclose(f);
    return false;
  }
  _img.resize(static_cast<size_t>(n));
  const size_t got = fread(_img.data(), 1, _img.size(), f);
  fclose(f);
  return got == _img.size();
}

bool SdCard::save_image(const std::string& path) const {
  FILE* f = fopen(path.c_str(), "wb");
  if (!f) return false;
  const size_t put = fwrite(_img.data(), 1, _img.size(), f);
  fclose(f);
  return put == _img.size();
}

bool SdCard::selected() const { return !_avr.port_bit(_cs) && _avr.is_output(_cs); }

void SdCard::queue_block(const uint8_t* data, size_t n) {
  _out.push_back(0xFF);  // access time
  _out.push_back(0xFE);  // start block token
  for (size_t i = 0; i < n; ++i) _out.push_back(data[i]);
  const uint16_t c = crc16(data, n);
  _out.push_back(static_cast<uint8_t>(c >> 8));
  _out.push_back(static_cast<uint8_t>(c & 0xFF));
}

uint8_t SdCard::transfer(uint8_t in) {
  ++_stats.bytes;
  if (getenv("HARNESS_SD_DEBUG") && _stats.bytes > 20000 && _stats.bytes < 20040)
    fprintf(stderr, "spi byte %02x at cycle %llu\n", in, static_cast<unsigned long long>(_avr.cycle()));
  if (!_present || !selected()) return 0xFF;
  // The card's byte for this transfer was decided before it saw `in`.
  uint8_t reply = 0xFF;
  if (!_out.empty()) {
    reply = _out.front();
    _out.pop_front();
  } else if (_avr.cycle() < _busy_until) {
    reply = 0x00;  // programming: MISO held low
  } else if (_multi_read) {
    if (_rblock * 512ull + 512 <= _img.size()) {
      queue_block(&_img[_rblock * 512ull], 512);
      ++_rblock;
      ++_stats.blocks_read;
    }
  }

  if (_rx != Rx::kNone) {
    if (_rx == Rx::kToken) {
      if (in == 0xFE || (in == 0xFC && _multi_write)) {
        _rx = Rx::kData;
        _wbuf.clear();
      } else if (in == 0xFD && _multi_write) {
        _multi_write = false;  // stop transmission token
        _rx = Rx::kNone;
        _busy_until = _avr.cycle() + _avr.us_to_cycles(busy_us);
      }
      return reply;
    }
    _wbuf.push_back(in);
    if (_wbuf.size() == 514) {  // 512 data + CRC16
      const uint16_t sent = static_cast<uint16_t>((_wbuf[512] << 8) | _wbuf[513]);
      if (_crc_on && sent != crc16(_wbuf.data(), 512)) {
        ++_stats.crc_errors;
        _out.push_back(0x0B);  // data rejected: CRC error
        _rx = _multi_write ? Rx::kToken : Rx::kNone;
        return reply;
      }
      bool ok = _wblock * 512ull + 512 <= _img.size();
      if (ok) memcpy(&_img[_wblock * 512ull], _wbuf.data(), 512);
      ++_stats.blocks_written;
      _out.push_back(ok ? 0x05 : 0x0D);  // data accepted / write error
      const bool slow = slow_every && (_stats.blocks_written % slow_every) == 0;
      _busy_until = _avr.cycle() + _avr.us_to_cycles(slow ? slow_us : busy_us);
      ++_wblock;
      _rx = _multi_write ? Rx::kToken : Rx::kNone;
    }
    return reply;
  }

  if (_cmd_len == 0) {
    if ((in & 0xC0) != 0x40) return reply;
  }
  _cmd[_cmd_len++] = in;
  if (_cmd_len == 6) {
    _cmd_len = 0;
    const uint32_t arg = (static_cast<uint32_t>(_cmd[1]) << 24) | (static_cast<uint32_t>(_cmd[2]) << 16) |
                         (static_cast<uint32_t>(_cmd[3]) << 8) | _cmd[4];
    _out.clear();
    // Cards check CRC7 on CMD0 and CMD8 always, on every command once CMD59 turned CRC on.
    const uint8_t cmd = static_cast<uint8_t>(_cmd[0] & 0x3F);
    if ((_crc_on || cmd == 0 || cmd == 8) && (_cmd[5] >> 1) != crc7(_cmd, 5)) {
      ++_stats.crc_errors;
      r1(static_cast<uint8_t>((_idle ? 0x01 : 0x00) | 0x08));  // com CRC error
      return reply;
    }
    command(cmd, arg);
  }
  return reply;
}

void SdCard::command(uint8_t cmd, uint32_t arg) {
  ++_stats.commands;
  const bool app = _app;
  _app = false;
  const uint8_t idle = _idle ? 0x01 : 0x00;
  if (app) {
    switch (cmd) {
      case 41:
        if (++_acmd41 >= 3) {
          _idle = false;
          _ready = true;
          if (!_stats.initialized) _stats.init_cycle = _avr.cycle();
          _stats.initialized = true;
        }
        r1(_idle ? 0x01 : 0x00);
        return;
      case 23: r1(idle); return;
      case 13: {
        r1(idle);
        _out.push_back(0x00);
        uint8_t status[64] = {};
        queue_block(status, sizeof(status));
        return;
      }
      default: break;
    }
  }
  switch (cmd) {
    case 0:
      _crc_on = false;
      _idle = true;
      _ready = false;
      _acmd41 = 0;
      _multi_read = _multi_write = false;
      _rx = Rx::kNone;
      r1(0x01);
      return;
    case 8:
      r1(idle);
      _out.push_back(0x00);
      _out.push_back(0x00);
      _out.push_back(static_cast<uint8_t>((arg >> 8) & 0x0F));
      _out.push_back(static_cast<uint8_t>(arg & 0xFF));
      return;
    case 55:
      _app = true;
      r1(idle);
      return;
    case 58: {
      r1(idle);
      const uint32_t ocr = (_ready ? 0x80000000u : 0u) | (_sdhc ? 0x40000000u : 0u) | 0x00FF8000u;
      for (int s = 24; s >= 0; s -= 8) _out.push_back(static_cast<uint8_t>(ocr >> s));
      return;
    }
    case 59:
      _crc_on = (arg & 1) != 0;
      r1(idle);
      return;
    case 16: r1(idle); return;
    case 9: {  // CSD
      uint8_t csd[16] = {};
      const uint32_t blocks = static_cast<uint32_t>(_img.size() / 512);
      if (_sdhc) {
        const uint32_t c_size = blocks / 1024 - 1;  // CSD v2: capacity = (C_SIZE + 1) * 512 KiB
        csd[0] = 0x40;
        csd[5] = 0x59;  // READ_BL_LEN 9
        csd[7] = static_cast<uint8_t>((c_size >> 16) & 0x3F);
        csd[8] = static_cast<uint8_t>(c_size >> 8);
        csd[9] = static_cast<uint8_t>(c_size);
      } else {
        // CSD v1: capacity = (C_SIZE + 1) * 2^(C_SIZE_MULT + 2) * 2^READ_BL_LEN, with 512-byte blocks.
        const uint32_t mult = 7;
        uint32_t c_size = blocks / (1u << (mult + 2)) - 1;
        csd[5] = 0x59;
        csd[6] = static_cast<uint8_t>((c_size >> 10) & 0x03);
        csd[7] = static_cast<uint8_t>(c_size >> 2);
        csd[8] = static_cast<uint8_t>((c_size & 3) << 6);
        csd[9] = static_cast<uint8_t>((mult >> 1) & 3);
        csd[10] = static_cast<uint8_t>((mult & 1) << 7);
      }
      csd[15] = 0x01;
      r1(idle);
      queue_block(csd, sizeof(csd));
      return;
    }
    case 10: {
      const uint8_t cid[16] = {0x03, 'S', 'D', 'H', 'A', 'R', 'N', 'S', 0x10, 0, 0, 0, 1, 0x01, 0x4A, 0x01};
      r1(idle);
      queue_block(cid, sizeof(cid));
      return;
    }
    case 13:
      r1(idle);
      _out.push_back(0x00);
      return;
    case 17: {
      const uint32_t b = block_of(arg);
      if (!_ready || b * 512ull + 512 > _img.size()) {
        r1(static_cast<uint8_t>(idle | 0x40));  // parameter error
        return;
      }
      r1(0x00);
      queue_block(&_img[b * 512ull], 512);
      ++_stats.blocks_read;
      return;
    }
    case 18:
      r1(_ready ? 0x00 : static_cast<uint8_t>(idle | 0x04));
      if (_ready) {
        _multi_read = true;
        _rblock = block_of(arg);
      }
      return;
    case 12:
      _multi_read = false;
      _out.clear();
      _out.push_back(0xFF);  // stuff byte
      r1(0x00);
      return;
    case 24:
    case 25:
      if (!_ready) {
        r1(static_cast<uint8_t>(idle | 0x04));
        return;
      }
      r1(0x00);
      _wblock = block_of(arg);
      _multi_write = cmd == 25;
      _rx = Rx::kToken;
      return;
    default:
      ++_stats.illegal;
      r1(static_cast<uint8_t>(idle | 0x04));  // illegal command
      return;
  }
}

}  // namespace harness
