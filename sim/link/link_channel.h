// SPDX-License-Identifier: MIT
#pragma once
// One direction of the board-to-board transport (issue 5 "Link transport"): each frame the sender
// hands over is delivered whole after latency_us, unless the channel loses it (random frame loss,
// or a blackout window covering its send time); surviving frames may have bytes corrupted. A
// corrupted frame is delivered AS IS — the CRC byte is never recomputed or fixed — so the
// receiving board's decoder (rover::link::check_frame) is what must reject it. Deterministic: one
// Rng per channel, seeded explicitly; the draws depend only on the frames sent.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "rover/link/frame_codec.h"
#include "sim/util/rng.h"

namespace rover {
namespace sim {

/// A time window [start_s, end_s) from the start of the run [s] (end_s = +infinity: to the end);
/// the same convention as the sensor FaultWindow.
struct LinkWindow {
  double start_s{0.0};
  double end_s{0.0};
  /// True when t_s lies in [start_s, end_s).
  bool contains(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

/// Transport and fault parameters, shared by both directions (each has its own random stream).
struct LinkParams {
  /// Time from the sender's tick to the frame being available to the receiver [us]: one 31-byte
  /// I2C transfer at 400 kHz plus the slave's receive ISR.
  std::uint32_t latency_us{500};
  /// Probability that a frame is lost whole (NACK, bus lock-up recovered by a timeout) [-].
  double frame_loss_rate{0.0};
  /// Probability that a byte is corrupted (XOR with a random non-zero mask) [-], while the
  /// corruption window is active.
  double byte_error_rate{0.0};
  /// Window [start, end) in which byte_error_rate applies (by send time) [s]; default: the whole run.
  double byte_error_start_s{0.0};
  double byte_error_end_s{std::numeric_limits<double>::infinity()};
  /// Blackouts: every frame sent inside one is lost (cable unplugged, bus held low) [s].
  std::vector<LinkWindow> blackouts;
};

/// Cumulative counts of one channel.
struct LinkStats {
  std::uint64_t sent{0};          ///< frames handed to the channel
  std::uint64_t lost{0};          ///< lost at random (frame_loss_rate)
  std::uint64_t blacked_out{0};   ///< lost to a blackout window
  std::uint64_t overflowed{0};    ///< dropped because too many frames were in flight
  std::uint64_t corrupted{0};     ///< delivered with at least one byte changed
  std::uint64_t bytes_corrupted{0};
  std::uint64_t delivered{0};     ///< handed to the receiver (intact or corrupted)
  /// Every frame that never reached the receiver.
  std::uint64_t dropped() const { return lost + blacked_out + overflowed; }
};

/// A frame in flight or delivered.
struct LinkFrame {
  std::uint8_t bytes[link::kWireBufferSize]{};
  std::uint8_t size{0};
  /// At least one byte differs from what the sender handed over.
  bool corrupted{false};
  /// Delivery time [us since the start of the run].
  std::uint64_t deliver_us{0};
};

/// One direction of the link: FIFO with constant latency, loss, corruption, blackouts.
class LinkChannel {
 public:
  /// Frames in flight at once; more are dropped (counted in overflowed). At the boards' rates
  /// (a frame per 20 ms, sub-millisecond latency) at most two are ever in flight.
  static constexpr std::size_t kCapacity = 16;

  /// Throws std::invalid_argument for a rate outside [0, 1] or a negative/NaN window.
  LinkChannel(const LinkParams& params, std::uint64_t seed);

  /// Hand over one frame at now_us [us since the start]; bytes beyond kWireBufferSize are cut
  /// (an Arduino Wire transfer cannot carry more).
  void send(std::uint64_t now_us, const std::uint8_t* bytes, std::size_t size);
  /// Next frame due by now_us, oldest first; false when none is due.
  bool receive(std::uint64_t now_us, LinkFrame* out);
  /// True when a frame is due by now_us.
  bool pending(std::uint64_t now_us) const { return _count > 0 && _ring[_head].deliver_us <= now_us; }
  /// Frames in flight.
  std::size_t in_flight() const { return _count; }
  /// Is t_s inside a blackout window?
  bool blackout_at(double t_s) const;

  const LinkStats& stats() const { return _stats; }
  const LinkParams& params() const { return _params; }

 private:
  bool corruption_at(double t_s) const {
    return _params.byte_error_rate > 0.0 &&
           LinkWindow{_params.byte_error_start_s, _params.byte_error_end_s}.contains(t_s);
  }

  LinkParams _params;
  Rng _rng;
  LinkStats _stats;
  LinkFrame _ring[kCapacity];
  std::size_t _head{0};
  std::size_t _count{0};
};

/// Throws std::invalid_argument naming the first bad field of params.
void validate(const LinkParams& params);

}  // namespace sim
}  // namespace rover
