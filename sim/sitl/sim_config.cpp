// SPDX-License-Identifier: MIT
#include "sim/sitl/sim_config.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rover {
namespace sim {

namespace {

constexpr double kEarthRadiusM = 6371000.0;  // MODEL.md section 12
constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("SimConfig.") + what);
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

void validate(const SimConfig& c) {
  require(finite(c.duration_s) && c.duration_s > 0.0 && c.duration_s <= 4000.0,
          "duration_s must be in (0, 4000] s (the boards' micros() wraps at 4295 s)");
  require(finite(c.board_period_s) && c.board_period_s >= 1e-4 && c.board_period_s <= 0.02,
          "board_period_s must be in [0.0001, 0.02] s");
  require(finite(c.physics_dt_s) && c.physics_dt_s >= 1e-6 && c.physics_dt_s <= c.board_period_s + 1e-12,
          "physics_dt_s must be in [1e-6, board_period_s] s");
  require(finite(c.record_period_s) && c.record_period_s >= 0.0, "record_period_s must be >= 0 s");
  require(finite(c.robot_length_m) && c.robot_length_m > 0.0, "robot_length_m must be > 0 m");
  require(finite(c.robot_width_m) && c.robot_width_m > 0.0, "robot_width_m must be > 0 m");
  require(finite(c.target_tolerance_m) && c.target_tolerance_m >= 0.0, "target_tolerance_m must be >= 0 m");
  require(finite(c.stop_after_reached_s) && c.stop_after_reached_s >= 0.0, "stop_after_reached_s must be >= 0 s");
  require(finite(c.initial.x_m) && finite(c.initial.y_m) && finite(c.initial.yaw_rad) &&
              finite(c.initial.omega_left_rad_s) && finite(c.initial.omega_right_rad_s),
          "initial must be finite");
  require(rover::app::config_valid(c.board), "board is not a valid BoardConfig (see app.config_valid)");
  validate(c.plant);
  validate(c.link);
}

void world_target_m(const SimConfig& c, double* x_m, double* y_m) {
  if (c.board.target_kind == rover::app::TargetKind::kGps) {
    const double d2r = kPi / 180.0;
    const double lat0 = c.world.origin_lat_deg * d2r;
    const double lon0 = c.world.origin_lon_deg * d2r;
    const double lat = static_cast<double>(c.board.target_lat_e7) * 1e-7 * d2r;
    const double lon = static_cast<double>(c.board.target_lon_e7) * 1e-7 * d2r;
    *x_m = kEarthRadiusM * std::cos(lat0) * (lon - lon0);
    *y_m = kEarthRadiusM * (lat - lat0);
    return;
  }
  const double tx = static_cast<double>(c.board.target_x_m);
  const double ty = static_cast<double>(c.board.target_y_m);
  const double cy = std::cos(c.initial.yaw_rad), sy = std::sin(c.initial.yaw_rad);
  *x_m = c.initial.x_m + cy * tx - sy * ty;
  *y_m = c.initial.y_m + sy * tx + cy * ty;
}

}  // namespace sim
}  // namespace rover
