// SPDX-License-Identifier: MIT
#pragma once
// Precomputed longitudinal shear force for speed: F_l as a function of the wheel-speed pair.
//
// The steady-state shear integral is homogeneous of degree zero in the wheel speeds: scaling
// (omega_l, omega_r) by c > 0 scales the residence time by 1/c and leaves theta, v*t, the shear
// displacement j and the sliding direction unchanged. So F_l depends only on the direction
// atan2(omega_r, omega_l), and a 1-D table over that angle is exact up to interpolation.
// F_r follows from mirror symmetry: F_r(omega_l, omega_r) = F_l(omega_r, omega_l).
// The direction is parametrised by the "diamond angle" d in [0, 4) (one division, no atan2).
#include <vector>

#include "sim/plant/shear_friction.h"

namespace rover {
namespace sim {

class FrictionTable {
 public:
  static constexpr int kDefaultSize = 2048;

  /// Tabulates F_l over the full circle of directions with the given quadrature.
  FrictionTable(const ShearFriction& friction, int size = kDefaultSize);

  /// Longitudinal forces (F_l, F_r) [N]; both 0 at rest.
  void longitudinal(double omega_left_rad_s, double omega_right_rad_s, double* left_n, double* right_n) const;

  int size() const { return _size; }

  /// Direction of (x, y) as a diamond angle in [0, 4): 0 along +x, 1 along +y, 2 along -x, 3 along -y.
  static double diamond_angle(double x, double y);

 private:
  double lookup(double omega_left_rad_s, double omega_right_rad_s) const;
  int _size{0};
  // F_l at diamond angle k * 4/size for k = -1 .. size + 2 (periodic padding for the cubic).
  std::vector<double> _force_n;
  double _inv_step{0.0};
};

}  // namespace sim
}  // namespace rover
