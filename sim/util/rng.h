// SPDX-License-Identifier: MIT
#pragma once
// Deterministic random numbers for the simulator: xoshiro256** seeded by splitmix64, with its own
// uniform and normal sampling (std::*_distribution output is implementation-defined, so a run would
// not reproduce bit for bit across standard libraries). Header-only.
#include <cmath>
#include <cstdint>

namespace rover {
namespace sim {

/// splitmix64 step (Vigna): advances *state and returns the next 64-bit value.
inline std::uint64_t splitmix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// xoshiro256** 1.0 (Blackman & Vigna) with uniform, normal and Bernoulli draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  /// Restart the sequence from seed (the four state words come from splitmix64(seed)).
  void reseed(std::uint64_t seed) {
    std::uint64_t sm = seed;
    for (auto& w : _s) w = splitmix64(&sm);
    _have_spare = false;
    _spare = 0.0;
  }

  /// Set the four state words directly (not all zero), e.g. for the reference vectors.
  void set_state(std::uint64_t s0, std::uint64_t s1, std::uint64_t s2, std::uint64_t s3) {
    _s[0] = s0;
    _s[1] = s1;
    _s[2] = s2;
    _s[3] = s3;
    _have_spare = false;
  }

  /// Next raw 64-bit value.
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(_s[1] * 5u, 7) * 9u;
    const std::uint64_t t = _s[1] << 17;
    _s[2] ^= _s[0];
    _s[3] ^= _s[1];
    _s[1] ^= _s[2];
    _s[0] ^= _s[3];
    _s[2] ^= t;
    _s[3] = rotl(_s[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) (n > 0), by the multiply-shift (Lemire) map without rejection;
  /// the bias is below 2^-32 for n < 2^32.
  std::uint64_t below(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>(next_u64()) * n) >> 64);
  }
  /// True with probability p.
  bool bernoulli(double p) { return p > 0.0 && uniform() < p; }
  /// Standard normal by Marsaglia's polar method (pairs; the spare is kept).
  double normal() {
    if (_have_spare) {
      _have_spare = false;
      return _spare;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    _spare = v * f;
    _have_spare = true;
    return u * f;
  }
  /// Normal with mean and standard deviation sigma.
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  /// A new independent generator (seeded from this one's output), for per-sensor streams.
  Rng split() { return Rng(next_u64()); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t _s[4]{};
  bool _have_spare{false};
  double _spare{0.0};
};

}  // namespace sim
}  // namespace rover
