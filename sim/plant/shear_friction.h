// SPDX-License-Identifier: MIT
#pragma once
// Contact shear forces of the skid-steer treads (MODEL.md section 7): the R-free Janosi-type
// shear-stress integral over the four contact patches, by tensor Gauss-Legendre quadrature.
// Body frame of Yu et al.: y_B forward, x_B to the right, z up; side sign sigma = -1 left, +1 right.
#include <array>

#include "sim/plant/plant_params.h"

namespace rover {
namespace sim {

/// Ground forces on the treads of one side.
struct SideForces {
  double longitudinal_n{0.0};  // F_i, forward positive (resists forward spin, propels the body)
  double lateral_n{0.0};       // F_x,i, to the right positive
  double yaw_moment_n_m{0.0};  // M_z about the CG, CCW positive
};

struct ContactForces {
  SideForces left;
  SideForces right;
  double yaw_moment_n_m() const { return left.yaw_moment_n_m + right.yaw_moment_n_m; }
};

class ShearFriction {
 public:
  static constexpr int kMaxNodes = 32;

  /// nodes: Gauss-Legendre points per patch dimension (MODEL.md 7.4: 8 gives ~3e-7 relative error).
  explicit ShearFriction(const PlantParams& params, int nodes = 8);

  /// Forces on one side for a body moving at v_m_s (forward) and yaw_rate_rad_s (CCW), with that
  /// side's wheel turning at omega_rad_s (forward rolling positive). side_sign: -1 left, +1 right.
  SideForces side(double v_m_s, double yaw_rate_rad_s, double omega_rad_s, int side_sign) const;

  /// Both sides, with v and yaw rate from the wheel speeds through Yu's kinematics (alpha).
  ContactForces evaluate(double omega_left_rad_s, double omega_right_rad_s) const;
  /// Only the longitudinal forces of evaluate() (the same values), for the plant's inner loop [N].
  void longitudinal(double omega_left_rad_s, double omega_right_rad_s, double* left_n, double* right_n) const;

  int nodes() const { return _nodes; }

 private:
  /// Copies what the quadrature kernel (shear_friction.cpp) reads into its argument block.
  template <typename Args>
  void fill_args(Args* a) const;
  struct Patch {
    double y_lo_m, y_hi_m;
    std::array<double, kMaxNodes> y_m;   // nodes along the patch
    std::array<double, kMaxNodes> wy;    // weights (include the Jacobian)
  };
  double _radius_m;
  double _half_track_m;
  double _alpha_track_m;
  double _p_mu_pa;            // p * mu, the saturated shear stress
  double _inv_shear_modulus;  // 1/K
  int _nodes;
  std::array<double, kMaxNodes> _x_m{};   // lateral offsets in the patch
  std::array<double, kMaxNodes> _wx{};
  std::array<Patch, 2> _patches{};        // front, rear
};

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton iteration on P_n; exact to rounding).
void gauss_legendre(int n, double* nodes, double* weights);

}  // namespace sim
}  // namespace rover
