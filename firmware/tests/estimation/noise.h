// SPDX-License-Identifier: MIT
#pragma once
// Deterministic Gaussian noise for the estimator tests: a fixed-seed 64-bit LCG and Box-Muller,
// so the trajectories (and the asserted errors) are the same on every machine and compiler.
#include <cmath>
#include <cstdint>

namespace rover_test {

class Noise {
 public:
  explicit Noise(uint64_t seed) : _state(seed * 2862933555777941757ull + 3037000493ull) {}

  /// Uniform in (0, 1).
  double uniform() {
    _state = _state * 6364136223846793005ull + 1442695040888963407ull;
    return (static_cast<double>(_state >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  /// Normal with mean 0 and the given standard deviation.
  float gauss(float sigma) {
    const double u1 = uniform();
    const double u2 = uniform();
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    return static_cast<float>(z * static_cast<double>(sigma));
  }

 private:
  uint64_t _state;
};

}  // namespace rover_test
