// SPDX-License-Identifier: MIT
#include "sim/link/link_channel.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rover {
namespace sim {

namespace {

void check_rate(const char* name, double value) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(std::string("LinkParams.") + name + " must be in [0, 1], got " + std::to_string(value));
  }
}

void check_window(const char* name, double start_s, double end_s) {
  if (!(start_s >= 0.0) || std::isinf(start_s) || !(end_s >= start_s)) {
    throw std::invalid_argument(std::string("LinkParams.") + name +
                                ": start_s must be finite and >= 0 and end_s >= start_s (inf = to the end)");
  }
}

}  // namespace

void validate(const LinkParams& params) {
  check_rate("frame_loss_rate", params.frame_loss_rate);
  check_rate("byte_error_rate", params.byte_error_rate);
  check_window("byte_error window", params.byte_error_start_s, params.byte_error_end_s);
  for (const LinkWindow& w : params.blackouts) check_window("blackouts", w.start_s, w.end_s);
  if (params.latency_us > 10000000u) throw std::invalid_argument("LinkParams.latency_us must be <= 10 s");
}

LinkChannel::LinkChannel(const LinkParams& params, std::uint64_t seed) : _params(params), _rng(seed) {
  validate(params);
}

bool LinkChannel::blackout_at(double t_s) const {
  for (const LinkWindow& w : _params.blackouts) {
    if (w.contains(t_s)) return true;
  }
  return false;
}

void LinkChannel::send(std::uint64_t now_us, const std::uint8_t* bytes, std::size_t size) {
  ++_stats.sent;
  const std::uint64_t deliver_us = now_us + _params.latency_us;
  if (!_params.blackouts.empty() &&
      (blackout_at(static_cast<double>(now_us) * 1e-6) || blackout_at(static_cast<double>(deliver_us) * 1e-6))) {
    ++_stats.blacked_out;
    return;
  }
  if (_params.frame_loss_rate > 0.0 && _rng.bernoulli(_params.frame_loss_rate)) {
    ++_stats.lost;
    return;
  }
  if (_count == kCapacity) {
    ++_stats.overflowed;
    return;
  }
  LinkFrame& f = _ring[(_head + _count) % kCapacity];
  ++_count;
  const std::size_t n = size < link::kWireBufferSize ? size : link::kWireBufferSize;
  if (n > 0) std::memcpy(f.bytes, bytes, n);
  f.size = static_cast<std::uint8_t>(n);
  f.deliver_us = deliver_us;
  f.corrupted = false;
  if (corruption_at(static_cast<double>(now_us) * 1e-6)) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!_rng.bernoulli(_params.byte_error_rate)) continue;
      // A random non-zero XOR mask: any bit pattern a noisy bus can produce, never a no-op.
      f.bytes[i] = static_cast<std::uint8_t>(f.bytes[i] ^ static_cast<std::uint8_t>(1u + _rng.below(255u)));
      ++_stats.bytes_corrupted;
      f.corrupted = true;
    }
  }
}

bool LinkChannel::receive(std::uint64_t now_us, LinkFrame* out) {
  if (!pending(now_us)) return false;
  *out = _ring[_head];
  _head = (_head + 1) % kCapacity;
  --_count;
  ++_stats.delivered;
  // Counted on delivery, not when sent: a corrupted frame still in flight when a run ends never
  // reached a board, so no board could have rejected (or accepted) it.
  if (out->corrupted) ++_stats.corrupted;
  return true;
}

}  // namespace sim
}  // namespace rover
