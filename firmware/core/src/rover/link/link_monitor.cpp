// SPDX-License-Identifier: MIT
#include "rover/link/link_monitor.h"

namespace rover {
namespace link {

uint8_t LinkMonitor::record(DecodeStatus status, uint8_t seq) {
  switch (status) {
    case DecodeStatus::kOk: break;
    case DecodeStatus::kBadLength: ++_counters.bad_length; return 0;
    case DecodeStatus::kBadCrc: ++_counters.bad_crc; return 0;
    case DecodeStatus::kBadVersion: ++_counters.bad_version; return 0;
    case DecodeStatus::kBadType: ++_counters.bad_type; return 0;
    case DecodeStatus::kBadValue: ++_counters.bad_value; return 0;
    default: ++_counters.bad_value; return 0;
  }
  ++_counters.ok;
  uint8_t lost = 0;
  if (_has_seq) {
    // Unsigned 8-bit difference: 255 -> 0 is a step of 1, not a gap.
    const uint8_t step = static_cast<uint8_t>(seq - _last_seq);
    if (step == 0) {
      ++_counters.duplicates;
    } else {
      lost = static_cast<uint8_t>(step - 1u);
      _counters.lost += lost;
    }
  }
  _last_seq = seq;
  _has_seq = true;
  return lost;
}

uint32_t LinkMonitor::count(DecodeStatus status) const {
  switch (status) {
    case DecodeStatus::kOk: return _counters.ok;
    case DecodeStatus::kBadLength: return _counters.bad_length;
    case DecodeStatus::kBadCrc: return _counters.bad_crc;
    case DecodeStatus::kBadVersion: return _counters.bad_version;
    case DecodeStatus::kBadType: return _counters.bad_type;
    case DecodeStatus::kBadValue: return _counters.bad_value;
  }
  return 0;
}

void LinkMonitor::reset() {
  _counters = LinkCounters();
  _last_seq = 0;
  _has_seq = false;
}

}  // namespace link
}  // namespace rover
