// SPDX-License-Identifier: MIT
#pragma once
// Three downward IR sensors (left, middle, right) -> LineState (1 = line seen), MODEL.md section 14.
// The modules' outputs are active low: LOW when the black line (low reflectance) is under them
// (seed I.B.5). An optional majority over the last N samples removes single-sample flicker at the
// line's edges; N = 1 (the default and the seed's behaviour) passes samples straight through,
// because each extra sample of filtering delays a turn by one sample period.
#include <stdint.h>

namespace rover {
namespace sensing {

/// Which sensors see the line (1 = line seen).
struct LineState {
  bool left{false};
  bool middle{false};
  bool right{false};

  /// 3-bit code L<<2 | M<<1 | R, as used by the line follower and the logs (0..7).
  uint8_t code() const {
    return static_cast<uint8_t>((left ? 4u : 0u) | (middle ? 2u : 0u) | (right ? 1u : 0u));
  }
  /// State from a 3-bit code (bits above bit 2 ignored).
  static LineState from_code(uint8_t code) {
    LineState s;
    s.left = (code & 4u) != 0;
    s.middle = (code & 2u) != 0;
    s.right = (code & 1u) != 0;
    return s;
  }
  /// True when no sensor sees the line.
  bool none() const { return !left && !middle && !right; }
  bool operator==(const LineState& o) const { return code() == o.code(); }
  bool operator!=(const LineState& o) const { return code() != o.code(); }
};

/// Pack three flags into the L<<2 | M<<1 | R code.
inline uint8_t line_code(bool left, bool middle, bool right) {
  LineState s;
  s.left = left;
  s.middle = middle;
  s.right = right;
  return s.code();
}

struct LineSensorsParams {
  /// True when a LOW pin level means "line seen" (the seed's modules).
  bool active_low{true};
  /// Majority over the last N samples per sensor, 1..8; 1 = no filtering. For even N a tie keeps
  /// the previous filtered value.
  uint8_t filter_samples{1};
};

/// Raw pin levels -> filtered line state.
class LineSensors {
 public:
  static constexpr uint8_t kMaxFilterSamples = 8;

  explicit LineSensors(const LineSensorsParams& params = LineSensorsParams());

  /// Take one sample of the three pin levels (true = HIGH); returns the filtered state.
  LineState update(bool left_high, bool middle_high, bool right_high);
  /// Filtered state after the last update().
  LineState state() const { return _state; }
  /// Unfiltered state of the last sample (polarity applied).
  LineState raw_state() const { return _raw; }
  const LineSensorsParams& params() const { return _params; }
  /// Forget the sample history (state back to none seen).
  void reset();

 private:
  bool vote(uint8_t history, bool previous) const;

  LineSensorsParams _params;
  uint8_t _samples{1};       // filter length, clamped to 1..8
  uint8_t _hist[3]{0, 0, 0};  // bit i = seen, i samples ago
  uint8_t _filled{0};
  LineState _state;
  LineState _raw;
};

}  // namespace sensing
}  // namespace rover
