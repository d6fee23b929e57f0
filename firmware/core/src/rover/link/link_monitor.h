// SPDX-License-Identifier: MIT
#pragma once
// Receiver-side link health: counts accepted frames, rejects by reason, and frames lost according
// to the sender's 8-bit sequence number (gaps modulo 256). Feed it every decode outcome.
// A gap is ambiguous beyond 255 frames (5 s at 50 Hz) and a sender reboot looks like a gap; both are
// harmless for what this is used for (statistics, the LCD, the log), the failsafe uses time.
#include <stdint.h>

#include "rover/link/frame_codec.h"

namespace rover {
namespace link {

/// Cumulative counts since construction or reset().
struct LinkCounters {
  uint32_t ok{0};           ///< frames accepted
  uint32_t lost{0};         ///< frames missing from the sequence between accepted frames
  uint32_t duplicates{0};   ///< accepted frames repeating the previous sequence number
  uint32_t bad_length{0};
  uint32_t bad_crc{0};
  uint32_t bad_version{0};
  uint32_t bad_type{0};
  uint32_t bad_value{0};

  /// Every rejected frame, whatever the reason.
  uint32_t rejected() const { return bad_length + bad_crc + bad_version + bad_type + bad_value; }
};

/// Link health seen by one receiver: feed it every decode outcome of the frames it receives.
class LinkMonitor {
 public:
  /// Count one decode outcome; seq is the frame's sequence number (used only when status is kOk).
  /// Returns the frames lost just before this one (0 for the first frame, a duplicate or a reject).
  uint8_t record(DecodeStatus status, uint8_t seq);

  const LinkCounters& counters() const { return _counters; }
  /// True once a frame was accepted (last_seq() is meaningful).
  bool has_seq() const { return _has_seq; }
  /// Sequence number of the last accepted frame.
  uint8_t last_seq() const { return _last_seq; }
  /// Count of one reject reason (kOk gives counters().ok).
  uint32_t count(DecodeStatus status) const;
  /// Forget counters and sequence (e.g. after the peer was reset on purpose).
  void reset();

 private:
  LinkCounters _counters;
  uint8_t _last_seq{0};
  bool _has_seq{false};
};

}  // namespace link
}  // namespace rover
