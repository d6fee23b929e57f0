// SPDX-License-Identifier: MIT
#pragma once
// SD card over SPI (SD Physical Layer Simplified Spec. v9.00 ch. 7): power-up clocks and CMD0 at
// <= 400 kHz, CMD8 (version 2 check), ACMD41 with HCS until ready, CMD58 for the addressing mode
// (SDHC/SDXC by block, SDSC by byte), CMD16 = 512 on SDSC, then full speed; CMD17 / CMD24 move
// one 512-byte block. Every wait has a timeout (Params). CRC7 is sent on every command; data CRC16
// is checked only with Params::use_crc (CMD59; ~0.6 ms per block on a 16 MHz AVR).
//
// Templated on the SPI port so the protocol is the same code on the AVR (avr_spi.h) and against
// the host tests' emulated card. Spi must provide:
//   void begin();                 pins and SPI master mode 0, CS high
//   void set_slow();              <= 400 kHz (initialisation)
//   void set_fast();              full speed (after initialisation)
//   void select(); void deselect();   CS low / high
//   uint8_t transfer(uint8_t out);    one byte both ways
//   void send(const uint8_t* src, uint16_t n);     n bytes out (input ignored)
//   void receive(uint8_t* dst, uint16_t n);        n bytes in (0xFF sent)
//   uint32_t now_ms();            monotonic milliseconds (wrap-safe differences)
#include <stdint.h>

#include "block_device.h"
#include "sd_protocol.h"

namespace rover {
namespace sd {

template <class Spi>
class SdCard {
 public:
  struct Params {
    /// Attempts of CMD0 before "no card" (each ~0.2 ms at 125 kHz; a missing card fails fast).
    uint8_t cmd0_attempts{10};
    /// ACMD41 polling time [ms] (the spec asks the host to allow at least 1 s).
    uint16_t init_timeout_ms{1500};
    /// Wait for a busy card before a command [ms].
    uint16_t busy_timeout_ms{600};
    /// Wait for the read start token [ms] (spec: 100 ms for SDHC).
    uint16_t read_timeout_ms{300};
    /// Wait for the end of a block write's programming [ms] (spec: 250 ms, SDXC 500 ms).
    uint16_t write_timeout_ms{600};
    /// Check and send CRC16 on data blocks (CMD59 on).
    bool use_crc{false};
    /// Return from write_block right after the card accepted the data, and wait for the end of
    /// programming before the next command instead. Order of writes on the card is unchanged (a
    /// card takes no command while busy); saves the programming time (~1 ms) in the caller's loop.
    bool defer_write_busy{false};
  };

  /// spi must outlive the card object.
  explicit SdCard(Spi& spi) : _spi(spi) {}
  SdCard(Spi& spi, const Params& params) : _spi(spi), _params(params) {}

  /// Initialise the card (blocking: <= ~init_timeout_ms with a card, a few ms without). True if usable.
  bool begin();
  /// Read block lba into dst[512].
  bool read_block(uint32_t lba, uint8_t* dst) { return read_block_prefix(lba, dst, kBlockSize); }
  /// Read block lba, keep its first n bytes in dst[0..n) and clock the rest past (dst[n..] stays
  /// as it was; the CRC, in CRC mode, still covers the whole block). Same time as a whole block.
  bool read_block_prefix(uint32_t lba, uint8_t* dst, uint16_t n);
  /// Write src[512] to block lba; true once the card accepted (and, unless deferred, programmed) it.
  bool write_block(uint32_t lba, const uint8_t* src);
  /// Wait until a deferred write has been programmed; true if the card is ready.
  bool wait_ready();
  /// One look at the card without waiting (2 SPI bytes): kBusy while a deferred write is still
  /// being programmed, kFailed once that has lasted longer than write_timeout_ms (or before begin()).
  DeviceReady poll_ready();

  /// This card as a BlockDevice for the FAT logger (keeps a pointer to this object).
  BlockDevice block_device() {
    BlockDevice d;
    d.context = this;
    d.read_block = &SdCard::read_thunk;
    d.write_block = &SdCard::write_thunk;
    d.poll_ready = &SdCard::ready_thunk;
    d.read_prefix = &SdCard::prefix_thunk;
    return d;
  }

  /// Card found by begin() (kNone before or after a failed begin).
  SdCardType type() const { return _type; }
  /// Reason of the last failure (kNone after success).
  SdError error() const { return _error; }
  /// Last R1 (or data response / token) byte seen, for diagnostics.
  uint8_t last_response() const { return _last; }
  /// OCR register read by CMD58 (0 for SD v1 cards).
  uint32_t ocr() const { return _ocr; }

 private:
  static bool read_thunk(void* ctx, uint32_t lba, uint8_t* block) {
    return static_cast<SdCard*>(ctx)->read_block(lba, block);
  }
  static bool write_thunk(void* ctx, uint32_t lba, const uint8_t* block) {
    return static_cast<SdCard*>(ctx)->write_block(lba, block);
  }
  static DeviceReady ready_thunk(void* ctx) { return static_cast<SdCard*>(ctx)->poll_ready(); }
  static bool prefix_thunk(void* ctx, uint32_t lba, uint8_t* block, uint16_t n) {
    return static_cast<SdCard*>(ctx)->read_block_prefix(lba, block, n);
  }

  bool fail(SdError e) {
    _spi.deselect();
    _spi.transfer(0xFF);
    _error = e;
    return false;
  }
  void end_transaction() {
    _spi.deselect();
    _spi.transfer(0xFF);  // a card drives MISO until it sees a clock with CS high
  }
  /// With CS low: wait until MISO reads 0xFF (card not busy).
  bool wait_not_busy(uint16_t timeout_ms) {
    const uint32_t start = _spi.now_ms();
    while (_spi.transfer(0xFF) != 0xFF) {
      if (static_cast<uint32_t>(_spi.now_ms() - start) > timeout_ms) return false;
    }
    return true;
  }
  /// With CS low: send a command, return R1 (0xFF = no response, or busy timeout).
  uint8_t command(uint8_t cmd, uint32_t arg) {
    if (cmd != kCmd0GoIdle && !wait_not_busy(_params.busy_timeout_ms)) {
      _last = 0xFF;
      return _last;
    }
    uint8_t frame[kCommandFrameSize];
    sd_command_frame(cmd, arg, frame);
    _spi.send(frame, kCommandFrameSize);
    uint8_t r = 0xFF;
    for (uint8_t i = 0; i < 10; ++i) {  // NCR: the response comes within 8 bytes
      r = _spi.transfer(0xFF);
      if ((r & 0x80u) == 0) break;
    }
    _last = r;
    return r;
  }
  uint8_t app_command(uint8_t cmd, uint32_t arg) {
    command(kCmd55AppCmd, 0);
    return command(cmd, arg);
  }
  uint32_t read_u32() {
    uint32_t v = 0;
    for (uint8_t i = 0; i < 4; ++i) v = (v << 8) | _spi.transfer(0xFF);
    return v;
  }
  bool address(uint32_t lba, uint32_t* addr) {
    if (_type == SdCardType::kNone) return false;
    if (_type == SdCardType::kSdV2Hc) {
      *addr = lba;
      return true;
    }
    if (lba > (0xFFFFFFFFu >> 9)) return false;
    *addr = lba << 9;
    return true;
  }

  Spi& _spi;
  Params _params{};
  SdCardType _type{SdCardType::kNone};
  SdError _error{SdError::kNone};
  uint8_t _last{0xFF};
  bool _busy_seen{false};    // poll_ready() found the card busy; since _busy_since_ms
  uint32_t _busy_since_ms{0};
  uint32_t _ocr{0};
};

template <class Spi>
bool SdCard<Spi>::begin() {
  if (_type != SdCardType::kNone) wait_ready();  // re-init: let a deferred write finish first
  _type = SdCardType::kNone;
  _busy_seen = false;
  _ocr = 0;
  _spi.begin();
  _spi.set_slow();
  _spi.deselect();
  // >= 74 clocks with CS and MOSI high put the card into native mode, ready for CMD0.
  for (uint8_t i = 0; i < 10; ++i) _spi.transfer(0xFF);

  // CMD0 with CS low selects SPI mode; retry because a card may still be finishing a write.
  uint8_t r = 0xFF;
  for (uint8_t i = 0; i < _params.cmd0_attempts && r != kR1Idle; ++i) {
    _spi.select();
    r = command(kCmd0GoIdle, 0);
    end_transaction();
  }
  if (r != kR1Idle) return fail(SdError::kNoCard);

  _spi.select();
  r = command(kCmd8SendIfCond, kCmd8Argument);
  bool v2 = false;
  if ((r & kR1IllegalCommand) == 0) {
    const uint32_t r7 = read_u32();
    if (r != kR1Idle || (r7 & 0xFFFu) != kCmd8Argument) return fail(SdError::kCmd8);
    v2 = true;
  }
  end_transaction();

  if (_params.use_crc) {
    _spi.select();
    r = command(kCmd59CrcOnOff, 1);
    end_transaction();
    if (r != kR1Idle) return fail(SdError::kCmd59);
  }

  const uint32_t start = _spi.now_ms();
  for (;;) {
    _spi.select();
    r = app_command(kAcmd41SendOpCond, v2 ? kAcmd41Hcs : 0u);
    end_transaction();
    if (r == 0) break;
    if (r != kR1Idle) return fail(SdError::kAcmd41Timeout);  // MMC or broken card: not supported
    if (static_cast<uint32_t>(_spi.now_ms() - start) > _params.init_timeout_ms) {
      return fail(SdError::kAcmd41Timeout);
    }
  }

  bool high_capacity = false;
  if (v2) {
    _spi.select();
    r = command(kCmd58ReadOcr, 0);
    _ocr = read_u32();
    end_transaction();
    if (r != 0) return fail(SdError::kCmd58);
    high_capacity = (_ocr & kOcrCcs) != 0;
  }
  if (!high_capacity) {
    _spi.select();
    r = command(kCmd16SetBlockLen, kBlockSize);
    end_transaction();
    if (r != 0) return fail(SdError::kCmd16);
  }
  _type = high_capacity ? SdCardType::kSdV2Hc : (v2 ? SdCardType::kSdV2Sc : SdCardType::kSdV1);
  _spi.set_fast();
  _error = SdError::kNone;
  return true;
}

template <class Spi>
bool SdCard<Spi>::read_block_prefix(uint32_t lba, uint8_t* dst, uint16_t n) {
  if (n > kBlockSize) n = kBlockSize;
  uint32_t addr;
  if (!address(lba, &addr)) {
    _error = (_type == SdCardType::kNone) ? SdError::kNotInitialized : SdError::kBadAddress;
    return false;
  }
  _spi.select();
  if (command(kCmd17ReadBlock, addr) != 0) return fail(SdError::kReadCommand);
  const uint32_t start = _spi.now_ms();
  uint8_t token;
  while ((token = _spi.transfer(0xFF)) == 0xFF) {
    if (static_cast<uint32_t>(_spi.now_ms() - start) > _params.read_timeout_ms) break;
  }
  _last = token;
  if (token != kDataStartToken) return fail(SdError::kReadToken);
  _spi.receive(dst, n);
  uint16_t sum = _params.use_crc ? sd_crc16(dst, n) : 0u;
  // The rest in chunks through receive(), whose loop overlaps the bytes (transfer() per byte
  // would take ~3x as long on the AVR).
  uint8_t scratch[16];
  for (uint16_t left = static_cast<uint16_t>(kBlockSize - n); left > 0;) {
    const uint16_t k = left < sizeof scratch ? left : static_cast<uint16_t>(sizeof scratch);
    _spi.receive(scratch, k);
    if (_params.use_crc) sum = sd_crc16_update(sum, scratch, k);
    left = static_cast<uint16_t>(left - k);
  }
  uint16_t crc = static_cast<uint16_t>(_spi.transfer(0xFF) << 8);
  crc = static_cast<uint16_t>(crc | _spi.transfer(0xFF));
  end_transaction();
  if (_params.use_crc && crc != sum) {
    _error = SdError::kReadCrc;
    return false;
  }
  _error = SdError::kNone;
  return true;
}

template <class Spi>
bool SdCard<Spi>::write_block(uint32_t lba, const uint8_t* src) {
  uint32_t addr;
  if (!address(lba, &addr)) {
    _error = (_type == SdCardType::kNone) ? SdError::kNotInitialized : SdError::kBadAddress;
    return false;
  }
  const uint16_t crc = _params.use_crc ? sd_crc16(src, kBlockSize) : 0xFFFFu;
  _spi.select();
  if (command(kCmd24WriteBlock, addr) != 0) return fail(SdError::kWriteCommand);
  _spi.transfer(0xFF);  // Nwr: at least one byte between response and data token
  _spi.transfer(kDataStartToken);
  _spi.send(src, kBlockSize);
  _spi.transfer(static_cast<uint8_t>(crc >> 8));
  _spi.transfer(static_cast<uint8_t>(crc));
  const uint8_t response = static_cast<uint8_t>(_spi.transfer(0xFF) & 0x1Fu);
  _last = response;
  if (response != kDataAccepted) return fail(SdError::kWriteRejected);
  if (!_params.defer_write_busy && !wait_not_busy(_params.write_timeout_ms)) {
    return fail(SdError::kBusyTimeout);
  }
  end_transaction();
  _error = SdError::kNone;
  return true;
}

template <class Spi>
bool SdCard<Spi>::wait_ready() {
  if (_type == SdCardType::kNone) return false;
  _spi.select();
  const bool ready = wait_not_busy(_params.write_timeout_ms);
  end_transaction();
  if (!ready) _error = SdError::kBusyTimeout;
  return ready;
}

template <class Spi>
DeviceReady SdCard<Spi>::poll_ready() {
  if (_type == SdCardType::kNone) return DeviceReady::kFailed;
  _spi.select();
  const uint8_t b = _spi.transfer(0xFF);
  end_transaction();
  if (b == 0xFF) {
    _busy_seen = false;
    return DeviceReady::kReady;
  }
  const uint32_t now = _spi.now_ms();
  if (!_busy_seen) {
    _busy_seen = true;
    _busy_since_ms = now;
  } else if (static_cast<uint32_t>(now - _busy_since_ms) > _params.write_timeout_ms) {
    _busy_seen = false;
    _error = SdError::kBusyTimeout;
    return DeviceReady::kFailed;
  }
  return DeviceReady::kBusy;
}

}  // namespace sd
}  // namespace rover
