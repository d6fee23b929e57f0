// SPDX-License-Identifier: MIT
#pragma once
// The simulated world (issue 5), ENU metres, yaw CCW from East: obstacles for the sonars and the
// footprint collision check, black tape polylines on the floor for the IR sensors, the GPS origin
// and magnetic disturbance regions (the seed report's room with an abnormal field).
#include <utility>
#include <vector>

namespace rover {
namespace sim {

/// Oriented rectangle: centre (cx, cy) [m], full side lengths sx (along its yaw) and sy [m], yaw [rad].
struct Box {
  double cx{0.0}, cy{0.0}, sx{0.0}, sy{0.0}, yaw_rad{0.0};
};
/// Disc (post, bin, chair leg): centre [m], radius [m].
struct Circle {
  double cx{0.0}, cy{0.0}, r{0.0};
};
/// Zero-thickness segment from (x0, y0) to (x1, y1) [m] (collision uses the robot footprint).
struct Wall {
  double x0{0.0}, y0{0.0}, x1{0.0}, y1{0.0};
};
/// Tape centreline polyline [m]; the width is World::tape_width_m.
struct TapePath {
  std::vector<std::pair<double, double>> points;
};
/// Disc where the horizontal magnetic field is rotated by deflection_rad (CCW positive, as seen
/// from above) and its magnitude multiplied by field_scale (steel, motors: the firmware's
/// disturbance check looks at the magnitude); overlapping regions add the deflections and multiply
/// the scales [m], [m], [rad], [-].
struct MagneticRegion {
  double cx{0.0}, cy{0.0}, radius_m{0.0}, deflection_rad{0.0};
  double field_scale{1.0};
};

class World {
 public:
  std::vector<Box> boxes;
  std::vector<Circle> circles;
  std::vector<Wall> walls;
  /// Width of every tape line [m] (common black electrical / gaffer tape: 19-50 mm).
  double tape_width_m{0.05};
  std::vector<TapePath> tapes;
  std::vector<MagneticRegion> magnetic;
  /// GPS origin (MODEL.md section 12): ENU (0, 0) is at this latitude/longitude [deg]. Default:
  /// Plymouth, the seed's site.
  bool has_gps_origin{false};
  double origin_lat_deg{50.377799};
  double origin_lon_deg{-4.126823};

  /// Nearest hit of a ray from (x, y) along angle_rad (ENU), up to max_range_m; returns false if
  /// none. incidence_rad = angle between the ray and the surface normal, in [0, pi/2] (for
  /// specular misses). Either output may be null. A ray starting inside a box or circle hits at 0.
  bool raycast(double x, double y, double angle_rad, double max_range_m, double* range_m,
               double* incidence_rad) const;
  /// Is the floor point on black tape (within tape_width_m / 2 of a tape centreline)?
  bool on_tape(double x, double y) const;
  /// Unsigned distance from a point to the nearest tape centreline [m] (+infinity without tapes),
  /// and (if progress is given) the progress along the FIRST tape path (0..1, by arc length) of
  /// the point of that path closest to (x, y) (0 without tapes).
  double tape_distance_m(double x, double y, double* progress = nullptr) const;
  /// Robot footprint (rectangle length_m along yaw x width_m, centred at (x, y)) overlaps an
  /// obstacle (box, circle or wall)?
  bool collides(double x, double y, double yaw, double length_m, double width_m) const;
  /// Clearance: distance from the footprint to the nearest obstacle [m] (0 if colliding, +infinity
  /// when the world has no obstacles).
  double clearance_m(double x, double y, double yaw, double length_m, double width_m) const;
  /// Magnetic deflection at a point (sum of regions, 0 outside) [rad].
  double magnetic_deflection_rad(double x, double y) const;
  /// Horizontal field magnitude factor at a point (product of the regions' field_scale, 1 outside).
  double magnetic_field_scale(double x, double y) const;
};

}  // namespace sim
}  // namespace rover
