// SPDX-License-Identifier: MIT
#pragma once
// Byte-stream framing for the UART variant of the link: COBS (Cheshire & Baker 1999) removes every
// 0x00 from the frame, so 0x00 can delimit packets: 0x00, COBS(frame), 0x00 on the wire.
// A receiver that starts mid-stream or sees garbage (motor noise, a reset peer) is back in step at
// the next 0x00, with no scanning and no length byte to trust; the leading 0x00 terminates any
// garbage before a frame, so the first frame after garbage is kept. The frame inside still carries
// its version, sequence and CRC (frame_codec.h); COBS only delimits.
#include <stddef.h>
#include <stdint.h>

#include "rover/link/frame_codec.h"

namespace rover {
namespace link {

/// Worst-case COBS size of n bytes: one code byte per started 254-byte block.
constexpr size_t cobs_max_encoded_size(size_t n) { return n + n / 254u + 1u; }
/// Longest UART packet of this protocol: delimiter, COBS(kMaxFrameSize), delimiter.
constexpr size_t kUartMaxEncodedSize = 1u + cobs_max_encoded_size(kMaxFrameSize) + 1u;
/// Longest decoded packet the deframer keeps; longer ones are discarded as overflow.
constexpr size_t kUartMaxPacketSize = kWireBufferSize;

/// COBS-encode len bytes (no delimiters) into out; returns the bytes written or 0 if cap is too small.
size_t cobs_encode(const uint8_t* in, size_t len, uint8_t* out, size_t cap);

/// 0x00 + COBS(frame) + 0x00 into out; returns the bytes written or 0 if cap is too small.
size_t uart_encode_frame(const uint8_t* frame, size_t len, uint8_t* out, size_t cap);

/// Counts since construction or reset().
struct UartDeframerCounters {
  uint32_t packets{0};     ///< complete packets delivered
  uint32_t overflows{0};   ///< packets longer than kUartMaxPacketSize, discarded
  uint32_t malformed{0};   ///< delimiter inside a COBS block (truncated packet), discarded
};

/// Streaming COBS decoder: feed received bytes one at a time.
class UartDeframer {
 public:
  /// Feed one byte. True when it completed a packet: packet()/packet_size() hold it until the next push.
  bool push(uint8_t byte);
  /// Decoded bytes of the last completed packet (a frame for decode_*_frame()).
  const uint8_t* packet() const { return _buf; }
  /// Size of the last completed packet [bytes].
  size_t packet_size() const { return _packet_size; }
  const UartDeframerCounters& counters() const { return _counters; }
  /// Drop any partial packet and the counters.
  void reset();

 private:
  void restart();
  void append(uint8_t byte);

  uint8_t _buf[kUartMaxPacketSize]{};
  UartDeframerCounters _counters;
  size_t _len{0};
  size_t _packet_size{0};
  uint8_t _code{0};       // code byte of the current block, 0 before the first
  uint8_t _remaining{0};  // data bytes still expected in the current block
  bool _in_packet{false};
  bool _discarding{false};
};

}  // namespace link
}  // namespace rover
