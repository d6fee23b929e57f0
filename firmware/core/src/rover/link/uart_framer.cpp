// SPDX-License-Identifier: MIT
#include "rover/link/uart_framer.h"

namespace rover {
namespace link {

size_t cobs_encode(const uint8_t* in, size_t len, uint8_t* out, size_t cap) {
  if (cap < cobs_max_encoded_size(len) || (len > 0 && in == nullptr) || out == nullptr) return 0;
  size_t code_pos = 0;
  size_t pos = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < len; ++i) {
    if (in[i] == 0) {
      out[code_pos] = code;
      code_pos = pos++;
      code = 1;
    } else {
      out[pos++] = in[i];
      ++code;
      if (code == 0xFFu) {  // a full block of 254 data bytes has no implied zero after it
        out[code_pos] = code;
        code_pos = pos++;
        code = 1;
      }
    }
  }
  out[code_pos] = code;
  return pos;
}

size_t uart_encode_frame(const uint8_t* frame, size_t len, uint8_t* out, size_t cap) {
  if (out == nullptr || cap < cobs_max_encoded_size(len) + 2u) return 0;
  out[0] = 0;
  const size_t n = cobs_encode(frame, len, out + 1, cap - 2u);
  if (n == 0) return 0;
  out[1 + n] = 0;
  return n + 2u;
}

void UartDeframer::restart() {
  _len = 0;
  _code = 0;
  _remaining = 0;
  _in_packet = false;
  _discarding = false;
}

void UartDeframer::reset() {
  restart();
  _packet_size = 0;
  _counters = UartDeframerCounters();
}

void UartDeframer::append(uint8_t byte) {
  if (_len >= kUartMaxPacketSize) {
    ++_counters.overflows;
    _discarding = true;
    return;
  }
  _buf[_len++] = byte;
}

bool UartDeframer::push(uint8_t byte) {
  if (byte == 0) {
    bool done = false;
    if (_discarding || !_in_packet) {
      // Overflow already counted; back-to-back delimiters are an empty gap, not a packet.
    } else if (_remaining != 0) {
      ++_counters.malformed;
    } else {
      _packet_size = _len;
      ++_counters.packets;
      done = true;
    }
    restart();
    return done;
  }
  if (_discarding) return false;
  _in_packet = true;
  if (_remaining == 0) {
    // A code byte. The previous block (if any, and not a full 254-byte one) ended in a zero.
    if (_code != 0 && _code != 0xFFu) append(0);
    _code = byte;
    _remaining = static_cast<uint8_t>(byte - 1u);
  } else {
    append(byte);
    --_remaining;
  }
  return false;
}

}  // namespace link
}  // namespace rover
