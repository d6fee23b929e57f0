// SPDX-License-Identifier: MIT
#pragma once
// Wheel (tread) speed and signed odometry from the edge timestamps of a single-channel slotted-disc
// encoder (seed I.B.3: FC-02, 20 slots, both edges => 40 edges/rev, 0.534 cm of tread per edge).
// The channel cannot see direction, so the caller supplies the commanded direction.
//
// Default (kPeriod): speed = (intervals spanned) * distance_per_edge / (time spanned by the last
// edges), using every edge of the last window_us (at least one interval), so the value is fresh at a
// 20 ms control rate instead of the seed's 500 ms; once no edge has come for longer than the longest
// recent interval it is bounded by distance_per_edge / (time since the last edge), so it decays, and
// it is 0 after timeout_us. Seed (kSeed): edges counted over a fixed
// seed_window_us (500 ms) times distance_per_edge / window, held until the next window closes.
#include <stdint.h>

#include "rover/util/ring_buffer.h"

namespace rover {
namespace sensing {

/// Speed estimator selection.
enum class EncoderSpeedVariant : uint8_t {
  kSeed = 0,    ///< seed: counted edges per fixed 500 ms window
  kPeriod = 1,  ///< default: period of the last edges, decaying when edges stop
};

struct EncoderSpeedParams {
  /// Slots (holes) of the encoder disc.
  uint8_t slots{20};
  /// Edges counted per slot: 2 when the ISR fires on CHANGE (both edges), 1 on RISING.
  uint8_t edges_per_slot{2};
  /// Wheel radius [m] (MODEL.md section 2); the disc turns with the wheel.
  float wheel_radius_m{0.034f};
  /// Edges closer than this to the previous accepted edge are switch bounce and rejected [us].
  uint32_t debounce_us{1000};
  /// kPeriod: edges younger than this are averaged (at least one interval is always used) [us].
  uint32_t window_us{20000};
  /// kPeriod: no edge for this long => speed 0, and the next edge starts a new period [us].
  uint32_t timeout_us{300000};
  /// kPeriod: average over an even number of intervals (whole slot periods) when the history allows,
  /// so the slot/bar width asymmetry of a cheap disc cancels instead of alternating the estimate.
  bool whole_slots{true};
  /// A new commanded direction applies only after a gap of this long without an edge (or at once
  /// to a stopped wheel): a wheel told to reverse keeps rolling the old way while it slows down,
  /// and counting those edges the new way put the odometry off by twice the stopping distance
  /// (several cm per reversal, every pivot of an escape). Around the reversal the wheel passes
  /// through zero speed, so the edge interval there is long: 25 ms is 0.21 m/s. 0: at once [us].
  uint32_t reverse_gap_us{25000};
  /// ... and at the latest this long after the reversal was commanded [us].
  uint32_t reverse_max_us{200000};
  /// kSeed: length of the counting window [us] (seed: 500 ms).
  uint32_t seed_window_us{500000};
  /// Which estimator update() runs.
  EncoderSpeedVariant variant{EncoderSpeedVariant::kPeriod};
};

/// Tread travel per counted edge, 2 pi r / (slots * edges_per_slot) [m]; 0 for a zero divisor.
float distance_per_edge_m(const EncoderSpeedParams& params);

/// Queue the encoder ISR fills with edge timestamps [us] (micros(), wrapping at 2^32).
typedef util::RingBuffer<uint32_t, 32> EncoderEdgeQueue;

/// One wheel's speed estimator and odometer.
class EncoderSpeed {
 public:
  /// Accepted edges remembered for the period estimate.
  static constexpr uint8_t kHistory = 16;

  explicit EncoderSpeed(const EncoderSpeedParams& params = EncoderSpeedParams());

  /// Commanded rolling direction applied to the following edges and to the speed sign:
  /// > 0 forward, < 0 reverse, 0 keeps the previous one (a released wheel coasts the same way).
  /// A reversal takes effect once the wheel has slowed to a stop (EncoderSpeedParams::reverse_gap_us).
  void set_direction(int8_t direction);
  /// Offer one edge timestamp [us]; false (and counted) if it is bounce or older than the last edge.
  bool add_edge(uint32_t t_us);
  /// Pop every queued edge into add_edge(); returns how many were accepted. On AVR the caller
  /// guards this with interrupts off, since the ISR pushes into the same queue.
  uint16_t drain(EncoderEdgeQueue* edges);
  /// Recompute the speed at time now_us (after the edges up to now were added); returns speed_m_s().
  float update(uint32_t now_us);

  /// Signed tread speed at the last update() [m/s] (sign = commanded direction).
  float speed_m_s() const { return _speed_m_s; }
  /// Signed tread distance since construction/reset(), ticks() * distance_per_edge [m].
  float distance_m() const;
  /// Signed count of accepted edges (direction applied).
  int32_t ticks() const { return _ticks; }
  /// Accepted edges (unsigned, wraps).
  uint32_t accepted_edges() const { return _accepted; }
  /// Rejected edges: bounce (closer than debounce_us) or out of order.
  uint32_t rejected_edges() const { return _rejected; }
  /// Timestamp of the last accepted edge [us]; meaningful when accepted_edges() > 0.
  uint32_t last_edge_us() const { return _last_edge_us; }
  /// Direction sign the edges are counted with now (+1 or -1): the commanded one once it applies.
  int8_t direction() const { return _direction; }
  /// Tread travel per edge [m].
  float distance_per_edge() const { return _dist_per_edge_m; }
  const EncoderSpeedParams& params() const { return _params; }
  /// Forget speed, history, counters and odometry; the next update() starts a new seed window.
  void reset();

 private:
  void settle_direction(uint32_t t_us, uint32_t gap_us);
  float update_period(uint32_t now_us) const;
  float update_seed(uint32_t now_us);
  uint32_t history_at(uint8_t age) const;  // 0 = newest accepted edge

  EncoderSpeedParams _params;
  float _dist_per_edge_m{0.0f};
  float _speed_m_s{0.0f};
  uint32_t _hist_us[kHistory]{};
  uint8_t _hist_head{0};   // index of the newest edge
  uint8_t _hist_count{0};  // edges of the current run (cleared after a timeout gap)
  uint32_t _last_edge_us{0};
  uint32_t _accepted{0};
  uint32_t _rejected{0};
  int32_t _ticks{0};
  int8_t _direction{1};
  int8_t _commanded{1};  // the last direction set; becomes _direction after a reverse gap
  bool _pending_timed{false};     // a reversal is pending and _pending_since_us is its start
  uint32_t _pending_since_us{0};
  // kSeed window
  bool _window_open{false};
  uint32_t _window_start_us{0};
  uint16_t _window_edges{0};
};

}  // namespace sensing
}  // namespace rover
