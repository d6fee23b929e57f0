// SPDX-License-Identifier: MIT
#include "sim/plant/friction_table.h"

#include <cmath>
#include <stdexcept>

namespace rover {
namespace sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

FrictionTable::FrictionTable(const ShearFriction& friction, int size) {
  if (size < 16) throw std::invalid_argument("friction table size must be at least 16");
  _force_n.resize(static_cast<std::size_t>(size) + 1);
  const double step = 2.0 * kPi / size;
  _inv_step = 1.0 / step;
  for (int k = 0; k <= size; ++k) {
    const double a = -kPi + step * k;
    // Unit wheel-speed vector in this direction; any positive scale gives the same force.
    _force_n[static_cast<std::size_t>(k)] = friction.evaluate(std::cos(a), std::sin(a)).left.longitudinal_n;
  }
}

double FrictionTable::lookup(double omega_left_rad_s, double omega_right_rad_s) const {
  if (omega_left_rad_s == 0.0 && omega_right_rad_s == 0.0) return 0.0;
  const int n = size();
  const double u = (std::atan2(omega_right_rad_s, omega_left_rad_s) + kPi) * _inv_step;
  int k = static_cast<int>(u);
  if (k >= n) k = n - 1;
  const double t = u - k;
  // Catmull-Rom on the periodic table (index n is the same direction as 0).
  auto at = [&](int i) { return _force_n[static_cast<std::size_t>(((i % n) + n) % n)]; };
  const double p0 = at(k - 1), p1 = at(k), p2 = at(k + 1), p3 = at(k + 2);
  return p1 + 0.5 * t * (p2 - p0 + t * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + t * (3.0 * (p1 - p2) + p3 - p0)));
}

void FrictionTable::longitudinal(double omega_left_rad_s, double omega_right_rad_s, double* left_n,
                                 double* right_n) const {
  *left_n = lookup(omega_left_rad_s, omega_right_rad_s);
  *right_n = lookup(omega_right_rad_s, omega_left_rad_s);
}

}  // namespace sim
}  // namespace rover
