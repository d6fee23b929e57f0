// SPDX-License-Identifier: MIT
#pragma once
// SD card SPI-mode protocol constants and checksums (SD Physical Layer Simplified Specification
// v9.00, ch. 7 "SPI Mode"): command frames with CRC7, R1 bits, data tokens, CRC16 of data blocks.
// Portable (no Arduino): the driver (sd_card.h) and the host's fake card share these.
#include <stddef.h>
#include <stdint.h>

namespace rover {
namespace sd {

/// Command indices used by the driver.
enum SdCommand : uint8_t {
  kCmd0GoIdle = 0,
  kCmd8SendIfCond = 8,
  kCmd13SendStatus = 13,
  kCmd16SetBlockLen = 16,
  kCmd17ReadBlock = 17,
  kCmd24WriteBlock = 24,
  kCmd55AppCmd = 55,
  kCmd58ReadOcr = 58,
  kCmd59CrcOnOff = 59,
  kAcmd41SendOpCond = 41,
};

/// R1 response bits (bit 7 is always 0 in a response).
constexpr uint8_t kR1Idle = 0x01;
constexpr uint8_t kR1IllegalCommand = 0x04;
constexpr uint8_t kR1CrcError = 0x08;
/// CMD8 argument: 2.7-3.6 V supply (VHS = 1) and check pattern 0xAA.
constexpr uint32_t kCmd8Argument = 0x000001AAu;
/// ACMD41 argument bit HCS: the host supports SDHC/SDXC.
constexpr uint32_t kAcmd41Hcs = 0x40000000u;
/// OCR bit 30 (CCS): the card is SDHC/SDXC, i.e. block-addressed.
constexpr uint32_t kOcrCcs = 0x40000000u;
/// OCR bit 31: power-up done (CCS valid).
constexpr uint32_t kOcrBusyDone = 0x80000000u;
/// Start token of a single-block read or write.
constexpr uint8_t kDataStartToken = 0xFE;
/// Data response (low 5 bits) after a written block: accepted, CRC error, write error.
constexpr uint8_t kDataAccepted = 0x05;
constexpr uint8_t kDataCrcError = 0x0B;
constexpr uint8_t kDataWriteError = 0x0D;
/// Length of a command frame [bytes].
constexpr uint8_t kCommandFrameSize = 6;

/// CRC7 (polynomial x^7 + x^3 + 1, initial 0) of data, as the 7-bit value.
uint8_t sd_crc7(const uint8_t* data, size_t len);
/// CRC16-CCITT (polynomial 0x1021, initial 0, "XMODEM") of data, as sent after a data block.
uint16_t sd_crc16(const uint8_t* data, size_t len);
/// CRC16 of the bytes before, crc, continued over data (sd_crc16(a + b) = update(sd_crc16(a), b)).
uint16_t sd_crc16_update(uint16_t crc, const uint8_t* data, size_t len);
/// Fill frame[kCommandFrameSize]: 0x40 | cmd, arg big-endian, (CRC7 << 1) | end bit.
void sd_command_frame(uint8_t cmd, uint32_t arg, uint8_t* frame);

/// What answered SD initialisation.
enum class SdCardType : uint8_t {
  kNone = 0,     ///< not initialised, or init failed
  kSdV1 = 1,     ///< SD version 1.x (no CMD8): byte-addressed, <= 2 GB
  kSdV2Sc = 2,   ///< SD version 2+ standard capacity: byte-addressed, <= 2 GB
  kSdV2Hc = 3,   ///< SDHC / SDXC: block-addressed
};

/// Why the last SD operation failed.
enum class SdError : uint8_t {
  kNone = 0,
  kNoCard = 1,          ///< no idle answer to CMD0 (no card, wiring, CS)
  kCmd8 = 2,            ///< CMD8 echo or voltage wrong: unusable card
  kAcmd41Timeout = 3,   ///< the card did not leave the idle state in time
  kCmd58 = 4,           ///< OCR read failed
  kCmd16 = 5,           ///< block length could not be set to 512
  kCmd59 = 6,           ///< CRC mode could not be enabled
  kNotInitialized = 7,  ///< read/write before a successful begin()
  kBusyTimeout = 8,     ///< the card stayed busy (MISO low) too long
  kReadCommand = 9,     ///< CMD17 rejected (R1 != 0)
  kReadToken = 10,      ///< no start token in time, or an error token
  kReadCrc = 11,        ///< data CRC mismatch (CRC mode only)
  kWriteCommand = 12,   ///< CMD24 rejected
  kWriteRejected = 13,  ///< data response: CRC or write error
  kBadAddress = 14,     ///< byte address of a standard-capacity card would overflow
};

}  // namespace sd
}  // namespace rover
