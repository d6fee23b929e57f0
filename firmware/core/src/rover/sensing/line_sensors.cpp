// SPDX-License-Identifier: MIT
#include "rover/sensing/line_sensors.h"

#include "rover/util/scalar.h"

namespace rover {
namespace sensing {

LineSensors::LineSensors(const LineSensorsParams& params)
    : _params(params),
      _samples(util::clamp<uint8_t>(params.filter_samples, 1, kMaxFilterSamples)) {}

void LineSensors::reset() {
  _hist[0] = _hist[1] = _hist[2] = 0;
  _filled = 0;
  _state = LineState();
  _raw = LineState();
}

bool LineSensors::vote(uint8_t history, bool previous) const {
  // Majority of the samples seen so far (up to _samples), so the first samples are not biased
  // towards "no line".
  uint8_t ones = 0;
  for (uint8_t i = 0; i < _filled; ++i) {
    if ((history >> i) & 1u) ++ones;
  }
  const uint8_t twice = static_cast<uint8_t>(2u * ones);
  if (twice > _filled) return true;
  if (twice < _filled) return false;
  return previous;
}

LineState LineSensors::update(bool left_high, bool middle_high, bool right_high) {
  const bool flip = _params.active_low;
  _raw.left = left_high != flip;
  _raw.middle = middle_high != flip;
  _raw.right = right_high != flip;
  if (_samples <= 1) {
    _state = _raw;
    return _state;
  }
  const bool seen[3] = {_raw.left, _raw.middle, _raw.right};
  const uint8_t mask = static_cast<uint8_t>((1u << _samples) - 1u);
  for (uint8_t k = 0; k < 3; ++k) {
    _hist[k] = static_cast<uint8_t>(((_hist[k] << 1) | (seen[k] ? 1u : 0u)) & mask);
  }
  if (_filled < _samples) ++_filled;
  LineState next;
  next.left = vote(_hist[0], _state.left);
  next.middle = vote(_hist[1], _state.middle);
  next.right = vote(_hist[2], _state.right);
  _state = next;
  return _state;
}

}  // namespace sensing
}  // namespace rover
