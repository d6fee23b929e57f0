// SPDX-License-Identifier: MIT
#include "sim/plant/friction_table.h"

#include <cmath>
#include <stdexcept>

namespace rover {
namespace sim {

double FrictionTable::diamond_angle(double x, double y) {
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

FrictionTable::FrictionTable(const ShearFriction& friction, int size) : _size(size) {
  if (size < 16) throw std::invalid_argument("friction table size must be at least 16");
  _force_n.resize(static_cast<std::size_t>(size) + 4);
  const double step = 4.0 / size;
  _inv_step = 1.0 / step;
  for (int k = -1; k <= size + 2; ++k) {
    // A wheel-speed pair with this diamond angle; any positive scale gives the same force.
    double d = step * k;
    d -= 4.0 * std::floor(d / 4.0);
    const int quadrant = static_cast<int>(d) & 3;
    const double f = d - std::floor(d);
    static const double kAxes[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    const double* a = kAxes[quadrant];
    const double* b = kAxes[(quadrant + 1) & 3];
    const double wl = (1.0 - f) * a[0] + f * b[0], wr = (1.0 - f) * a[1] + f * b[1];
    _force_n[static_cast<std::size_t>(k + 1)] = friction.evaluate(wl, wr).left.longitudinal_n;
  }
}

double FrictionTable::lookup(double omega_left_rad_s, double omega_right_rad_s) const {
  if (omega_left_rad_s == 0.0 && omega_right_rad_s == 0.0) return 0.0;
  const double u = diamond_angle(omega_left_rad_s, omega_right_rad_s) * _inv_step;
  int k = static_cast<int>(u);
  if (k >= _size) k = _size - 1;
  const double t = u - k;
  // Catmull-Rom through table entries k-1 .. k+2 (stored shifted by one).
  const double* p = &_force_n[static_cast<std::size_t>(k)];
  const double p0 = p[0], p1 = p[1], p2 = p[2], p3 = p[3];
  return p1 + 0.5 * t * (p2 - p0 + t * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + t * (3.0 * (p1 - p2) + p3 - p0)));
}

void FrictionTable::longitudinal(double omega_left_rad_s, double omega_right_rad_s, double* left_n,
                                 double* right_n) const {
  *left_n = lookup(omega_left_rad_s, omega_right_rad_s);
  *right_n = lookup(omega_right_rad_s, omega_left_rad_s);
}

}  // namespace sim
}  // namespace rover
