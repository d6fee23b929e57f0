// SPDX-License-Identifier: MIT
#include "rover/sensing/encoder_speed.h"

#include "rover/math/angle.h"
#include "rover/util/scalar.h"

namespace rover {
namespace sensing {

namespace {

// Elapsed time from `from_us` to `to_us` on the wrapping micros() clock; negative when `to` is
// earlier. Valid while the true gap is below 2^31 us (35 min), which the staleness rule guarantees.
int32_t elapsed_us(uint32_t from_us, uint32_t to_us) {
  return static_cast<int32_t>(to_us - from_us);
}

}  // namespace

float distance_per_edge_m(const EncoderSpeedParams& params) {
  const uint16_t edges_per_rev =
      static_cast<uint16_t>(static_cast<uint16_t>(params.slots) * params.edges_per_slot);
  if (edges_per_rev == 0) return 0.0f;
  return math::kTwoPi * params.wheel_radius_m / static_cast<float>(edges_per_rev);
}

EncoderSpeed::EncoderSpeed(const EncoderSpeedParams& params)
    : _params(params), _dist_per_edge_m(distance_per_edge_m(params)) {}

void EncoderSpeed::reset() {
  const EncoderSpeedParams p = _params;
  *this = EncoderSpeed(p);
}

void EncoderSpeed::set_direction(int8_t direction) {
  if (direction == 0) return;
  const int8_t before = _commanded;
  _commanded = direction > 0 ? 1 : -1;
  if (_commanded != before) _pending_timed = false;  // a new reversal: its time starts at the next event
  // A stopped wheel (no edge history) turns whichever way it is told from its first edge.
  if (_params.reverse_gap_us == 0 || _hist_count == 0) _direction = _commanded;
}

void EncoderSpeed::settle_direction(uint32_t t_us, uint32_t gap_us) {
  if (_commanded == _direction) return;
  if (!_pending_timed) {
    _pending_timed = true;
    _pending_since_us = t_us;
  }
  // The gap shows the wheel passing through zero speed; the time bound covers a reversal whose
  // stop fell just after an edge (the edge back over the same slot comes at once, no gap), which
  // would otherwise keep the old sign while the wheel speeds up the new way.
  const int32_t pending_us = elapsed_us(_pending_since_us, t_us);
  if (gap_us >= _params.reverse_gap_us || (pending_us > 0 && static_cast<uint32_t>(pending_us) >= _params.reverse_max_us)) {
    _direction = _commanded;
    _pending_timed = false;
  }
}

uint32_t EncoderSpeed::history_at(uint8_t age) const {
  return _hist_us[(_hist_head + kHistory - age) % kHistory];
}

bool EncoderSpeed::add_edge(uint32_t t_us) {
  if (_hist_count > 0) {
    const int32_t gap_us = elapsed_us(_last_edge_us, t_us);
    if (gap_us < 0 || static_cast<uint32_t>(gap_us) < _params.debounce_us) {
      if (_rejected != UINT32_MAX) ++_rejected;
      return false;
    }
    // A pending reversal applies to the first edge after a gap long enough for the wheel to
    // have passed through zero speed.
    settle_direction(t_us, static_cast<uint32_t>(gap_us));
    // After a stop the interval to the last edge measures the stop, not the speed: start over.
    if (static_cast<uint32_t>(gap_us) > _params.timeout_us) _hist_count = 0;
  } else {
    _direction = _commanded;
  }
  _hist_head = static_cast<uint8_t>((_hist_head + 1u) % kHistory);
  _hist_us[_hist_head] = t_us;
  if (_hist_count < kHistory) ++_hist_count;
  _last_edge_us = t_us;
  ++_accepted;
  _ticks += _direction;
  if (_window_edges != UINT16_MAX) ++_window_edges;
  return true;
}

uint16_t EncoderSpeed::drain(EncoderEdgeQueue* edges) {
  uint16_t accepted = 0;
  uint32_t t_us = 0;
  while (edges->pop(&t_us)) {
    if (add_edge(t_us)) ++accepted;
  }
  return accepted;
}

float EncoderSpeed::distance_m() const { return static_cast<float>(_ticks) * _dist_per_edge_m; }

float EncoderSpeed::update(uint32_t now_us) {
  // An edge history older than the timeout is dropped here, at the control rate, so that the
  // wrapping comparison in add_edge() never sees a gap beyond 2^31 us.
  if (_hist_count > 0) {
    const int32_t age_us = elapsed_us(_last_edge_us, now_us);
    if (age_us > 0 && static_cast<uint32_t>(age_us) > _params.timeout_us) _hist_count = 0;
    // No edge for a reverse gap: the wheel has stopped (or is about to), the reversal applies.
    settle_direction(now_us, age_us > 0 ? static_cast<uint32_t>(age_us) : 0u);
  }
  if (_params.variant == EncoderSpeedVariant::kSeed) {
    _speed_m_s = update_seed(now_us);
  } else {
    _speed_m_s = update_period(now_us);
  }
  return _speed_m_s;
}

float EncoderSpeed::update_period(uint32_t now_us) const {
  if (_hist_count < 2) return 0.0f;
  int32_t age_last_us = elapsed_us(_last_edge_us, now_us);
  if (age_last_us < 0) age_last_us = 0;  // an edge stamped just after now was read
  if (static_cast<uint32_t>(age_last_us) > _params.timeout_us) return 0.0f;

  // Edges inside the window, newest first.
  uint8_t in_window = 1;
  while (in_window < _hist_count) {
    int32_t age_us = elapsed_us(history_at(in_window), now_us);
    if (age_us < 0) age_us = 0;
    if (static_cast<uint32_t>(age_us) > _params.window_us) break;
    ++in_window;
  }
  uint8_t intervals = static_cast<uint8_t>(in_window > 1 ? in_window - 1 : 1);
  if (_params.whole_slots && _params.edges_per_slot == 2 && (intervals % 2u) == 1u) {
    // Extend by one older edge when there is one, else shorten (keeping at least one interval).
    if (intervals + 1u < _hist_count) {
      ++intervals;
    } else if (intervals > 1) {
      --intervals;
    }
  }
  const uint32_t span_us = _last_edge_us - history_at(intervals);
  if (span_us == 0) return 0.0f;
  uint32_t longest_us = 0;
  for (uint8_t i = 0; i < intervals; ++i) {
    longest_us = util::max_of(longest_us, history_at(i) - history_at(static_cast<uint8_t>(i + 1u)));
  }
  const float span_s = static_cast<float>(span_us) * 1e-6f;
  float speed_m_s = _dist_per_edge_m * static_cast<float>(intervals) / span_s;
  // No edge for longer than the longest recent interval: at the estimated speed one would have
  // come, so the wheel is slower than one edge per (time since the last edge). Bound the estimate
  // by that and let it decay instead of holding a stale value. (The longest interval, not the mean
  // period, so the long half of an asymmetric slot does not trigger it at constant speed.)
  if (static_cast<uint32_t>(age_last_us) > longest_us) {
    const float age_s = static_cast<float>(age_last_us) * 1e-6f;
    speed_m_s = util::min_of(speed_m_s, _dist_per_edge_m / age_s);
  }
  return static_cast<float>(_direction) * speed_m_s;
}

float EncoderSpeed::update_seed(uint32_t now_us) {
  if (!_window_open) {
    _window_open = true;
    _window_start_us = now_us;
    _window_edges = 0;
    return 0.0f;
  }
  const int32_t elapsed = elapsed_us(_window_start_us, now_us);
  if (elapsed <= 0 || static_cast<uint32_t>(elapsed) < _params.seed_window_us) return _speed_m_s;
  const float elapsed_s = static_cast<float>(elapsed) * 1e-6f;
  const float speed_m_s =
      static_cast<float>(_direction) * static_cast<float>(_window_edges) * _dist_per_edge_m / elapsed_s;
  _window_start_us = now_us;
  _window_edges = 0;
  return speed_m_s;
}

}  // namespace sensing
}  // namespace rover
